/* status.c — the words for balloon_status codes (and, through libcont, for
 * cont_status), and the last SUNDIALS flag a shot or solve met. */
#include "balloon/balloon.h"

#include <stdio.h>

#include <cont/system.h>

#include "sundials_flag.h"

const char *balloon_strerror(int status)
{
  if (status >= 0 && status < 100) return cont_strerror(status);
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
  case BALLOON_EINTERRUPTED: return "interrupted";
  }
  return "unknown status";
}

static _Thread_local char last_flag[64];

void balloon_note_sundials_flag(const char *name)
{
  snprintf(last_flag, sizeof last_flag, "%s", name ? name : "");
}

const char *balloon_last_sundials_flag(void)
{
  static _Thread_local char out[64];
  snprintf(out, sizeof out, "%s", last_flag);
  last_flag[0] = '\0';
  return out;
}

const char *balloon_version(void) { return BALLOON_LIB_VERSION; }
