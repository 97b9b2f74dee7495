/* status.h — named status codes shared by every balloon module.
 *
 * One status space with libcont's (<cont/system.h>): success is 0 in both
 * (BALLOON_OK = CONT_OK), libcont's failures are 1..99 and balloon's are
 * 100 and up, so a code from either layer means one thing, and
 * balloon_strerror names both. */
#ifndef BALLOON_STATUS_H
#define BALLOON_STATUS_H

#ifdef __cplusplus
extern "C" {
#endif

typedef enum {
  BALLOON_OK = 0,
  BALLOON_EINVAL = 100, /* a parameter or option is out of its domain */
  BALLOON_ENOMEM,      /* allocation failed */
  BALLOON_ESLACK,      /* the tension vanished: the string went slack */
  BALLOON_EINTEGRATE,  /* the integrator (CVODES) failed on a shot */
  BALLOON_ENOCONV,     /* Newton (KINSOL) did not converge */
  BALLOON_EFOLD,       /* stepping toward a target met a fold it cannot pass */
  BALLOON_EUNBOUNDED,  /* the branch runs off to unbounded tension */
  BALLOON_ENOTFOUND,   /* a search found no solution */
  BALLOON_EIO,         /* a file could not be read or written */
  BALLOON_EIMPOSSIBLE, /* the model allows no balloon here (below p_e's least value) */
  BALLOON_ETOOMANY,    /* the balloon would cross the axis more often than a search follows */
  BALLOON_EINTERRUPTED /* the caller asked a long search to stop (balloon_solver_set_interrupt) */
} balloon_status;

/* The phrase for a balloon_status or a cont_status. */
const char *balloon_strerror(int status);

/* The name of the last CVODES or KINSOL failure a shot or Newton solve in
 * this thread met (CVodeGetReturnFlagName, KINGetReturnFlagName), e.g.
 * "CV_TOO_MUCH_WORK", or "" when there was none since the last call;
 * reading it clears it. */
const char *balloon_last_sundials_flag(void);

#ifdef __cplusplus
}
#endif

#endif
