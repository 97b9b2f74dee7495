/* status.c — the words for balloon_status codes. */
#include "balloon/status.h"

const char *balloon_strerror(int status)
{
  switch ((balloon_status)status) {
  case BALLOON_OK: return "success";
  case BALLOON_EINVAL: return "invalid parameter";
  case BALLOON_ENOMEM: return "out of memory";
  case BALLOON_ESLACK: return "the tension vanished (slack string)";
  case BALLOON_EINTEGRATE: return "the integrator failed on a shot";
  case BALLOON_ENOCONV: return "Newton's method did not converge";
  case BALLOON_EFOLD: return "the branch folds back before the target";
  case BALLOON_EUNBOUNDED: return "the branch runs off to unbounded tension";
  case BALLOON_ENOTFOUND: return "no balloon found";
  case BALLOON_EIO: return "input/output error";
  case BALLOON_EIMPOSSIBLE: return "the model allows no balloon here";
  case BALLOON_ETOOMANY: return "the balloon would cross the axis too often to search for";
  }
  return "unknown status";
}
