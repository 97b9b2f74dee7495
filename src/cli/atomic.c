/* atomic.c — temporary file, then rename (see atomic.h). */
#define _POSIX_C_SOURCE 200809L
#include "atomic.h"

#include <errno.h>
#include <signal.h>
#include <stdlib.h>
#include <string.h>
#include <unistd.h>

/* The temporary file the signal handler must remove (one at a time). */
static char pending[4096 + 32];
static volatile sig_atomic_t have_pending = 0;

static void on_signal(int sig)
{
  if (have_pending) unlink(pending);
  signal(sig, SIG_DFL);
  raise(sig);
}

static void install_handlers(void)
{
  static int installed = 0;
  if (installed) return;
  installed = 1;
  struct sigaction sa;
  memset(&sa, 0, sizeof sa);
  sa.sa_handler = on_signal;
  sigemptyset(&sa.sa_mask);
  sigaction(SIGINT, &sa, NULL);
  sigaction(SIGTERM, &sa, NULL);
  sigaction(SIGHUP, &sa, NULL);
}

int atomic_open(atomic_file *af, const char *path)
{
  if (strlen(path) >= sizeof af->path) return ENAMETOOLONG;
  install_handlers();
  strcpy(af->path, path);
  snprintf(af->tmp, sizeof af->tmp, "%s.tmp.%ld", path, (long)getpid());
  memcpy(pending, af->tmp, sizeof pending);
  have_pending = 1;
  af->fp = fopen(af->tmp, "w");
  if (!af->fp) {
    have_pending = 0;
    return errno ? errno : EIO;
  }
  return 0;
}

int atomic_commit(atomic_file *af)
{
  int err = 0;
  if (fflush(af->fp) != 0 || ferror(af->fp)) err = errno ? errno : EIO;
  if (!err && fsync(fileno(af->fp)) != 0) err = errno;
  if (fclose(af->fp) != 0 && !err) err = errno ? errno : EIO;
  af->fp = NULL;
  if (!err && rename(af->tmp, af->path) != 0) err = errno;
  if (err) unlink(af->tmp);
  have_pending = 0;
  return err;
}

void atomic_abort(atomic_file *af)
{
  if (af->fp) fclose(af->fp);
  af->fp = NULL;
  unlink(af->tmp);
  have_pending = 0;
}
