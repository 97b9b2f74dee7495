/* atomic.c — temporary file, then rename (see atomic.h). */
#define _GNU_SOURCE
#include "atomic.h"

#include <ctype.h>
#include <dirent.h>
#include <errno.h>
#include <limits.h>
#include <signal.h>
#include <stdlib.h>
#include <string.h>
#include <sys/stat.h>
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

void atomic_pending(const char *tmp)
{
  if (!tmp || strlen(tmp) >= sizeof pending) {
    have_pending = 0;
    return;
  }
  install_handlers();
  have_pending = 0;
  memcpy(pending, tmp, strlen(tmp) + 1);
  have_pending = 1;
}

const char *atomic_strerror(int err)
{
  return err == ATOMIC_ENOTREG ? "not a regular file (refusing to replace it)" : strerror(err);
}

int atomic_open(atomic_file *af, const char *path)
{
  if (strlen(path) >= sizeof af->path) return ENAMETOOLONG;
  struct stat st, lst;
  if (stat(path, &st) == 0) {
    if (!S_ISREG(st.st_mode)) return ATOMIC_ENOTREG;
    /* a link to a regular file: replace the file, keep the link */
    if (lstat(path, &lst) == 0 && S_ISLNK(lst.st_mode)) {
      char real[PATH_MAX];
      if (!realpath(path, real) || strlen(real) >= sizeof af->path) return errno ? errno : ENAMETOOLONG;
      strcpy(af->path, real);
    } else {
      strcpy(af->path, path);
    }
  } else if (lstat(path, &lst) == 0) {
    return ATOMIC_ENOTREG;           /* a dangling link */
  } else {
    strcpy(af->path, path);
  }
  install_handlers();
  snprintf(af->tmp, sizeof af->tmp, "%s.tmp.%ld", af->path, (long)getpid());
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

/* The PID in NAME.tmp.PID or NAME.tmp.PID.EXT, or 0 if name is not one. */
static long temp_pid(const char *name)
{
  for (const char *p = strstr(name, ".tmp."); p; p = strstr(p + 1, ".tmp.")) {
    const char *d = p + 5, *e = d;
    while (isdigit((unsigned char)*e)) e++;
    if (e > d && e - d < 10 && (*e == '\0' || (*e == '.' && !strchr(e + 1, '.')))) return strtol(d, NULL, 10);
  }
  return 0;
}

int atomic_clean_dir(const char *dir, int all)
{
  DIR *d = opendir(dir);
  if (!d) return 0;
  int removed = 0;
  struct dirent *e;
  while ((e = readdir(d))) {
    long pid = temp_pid(e->d_name);
    if (pid <= 0) continue;
    if (!all && (pid == (long)getpid() || kill((pid_t)pid, 0) == 0 || errno != ESRCH)) continue;
    char path[8192];
    snprintf(path, sizeof path, "%s/%s", dir, e->d_name);
    struct stat st;
    if (lstat(path, &st) == 0 && S_ISREG(st.st_mode) && unlink(path) == 0) removed++;
  }
  closedir(d);
  return removed;
}
