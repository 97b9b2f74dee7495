/* status.h — named status codes shared by every balloon module.
 *
 * Every function that can fail returns one of these; balloon_strerror()
 * turns it into the phrase the command-line program prints. */
#ifndef BALLOON_STATUS_H
#define BALLOON_STATUS_H

typedef enum {
  BALLOON_OK = 0,
  BALLOON_EINVAL,      /* a parameter or option is out of its domain */
  BALLOON_ENOMEM,      /* allocation failed */
  BALLOON_ESLACK,      /* the tension vanished: the string went slack */
  BALLOON_EINTEGRATE,  /* the integrator (CVODES) failed on a shot */
  BALLOON_ENOCONV,     /* Newton (KINSOL) did not converge */
  BALLOON_EFOLD,       /* stepping toward a target met a fold it cannot pass */
  BALLOON_EUNBOUNDED,  /* the branch runs off to unbounded tension */
  BALLOON_ENOTFOUND,   /* a search found no solution */
  BALLOON_EIO,         /* a file could not be read or written */
  BALLOON_EIMPOSSIBLE, /* the model allows no balloon here (below p_e's least value) */
  BALLOON_ETOOMANY     /* the balloon would cross the axis more often than a search follows */
} balloon_status;

const char *balloon_strerror(int status);

#endif
