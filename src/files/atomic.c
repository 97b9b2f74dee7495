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

/* The temporary files the signal handler must remove: every one open (a
 * simulation writes its series, its snapshots and a frame at once), and
 * slot 0 for another's (atomic_pending).  Plain arrays and flags: the
 * handler may read them at any moment. */
enum { PENDING = 16 };
static char pending[PENDING][4096 + 32];
static volatile sig_atomic_t have_pending[PENDING];

static void on_signal(int sig)
{
  for (int k = 0; k < PENDING; k++)
    if (have_pending[k]) unlink(pending[k]);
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

/* a free slot (1 ..) holding tmp, or −1 when every one is taken */
static int pend(const char *tmp)
{
  install_handlers();
  for (int k = 1; k < PENDING; k++)
    if (!have_pending[k]) {
      memcpy(pending[k], tmp, strlen(tmp) + 1);
      have_pending[k] = 1;
      return k;
    }
  return -1;
}

static void unpend(int slot)
{
  if (slot > 0 && slot < PENDING) have_pending[slot] = 0;
}

void atomic_pending(const char *tmp)
{
  have_pending[0] = 0;
  if (!tmp || strlen(tmp) >= sizeof pending[0]) return;
  install_handlers();
  memcpy(pending[0], tmp, strlen(tmp) + 1);
  have_pending[0] = 1;
}

const char *atomic_strerror(int err)
{
  if (err == ATOMIC_ENOTREG) return "not a regular file (refusing to replace it)";
  if (err == ATOMIC_ELINK) return "a symbolic link (a name the command writes is not followed out of its folder)";
  return strerror(err);
}

/* the last failure of an open or a commit, for the message that follows it */
static int last_error;

static int failed(int err)
{
  if (err) last_error = err;
  return err;
}

const char *atomic_last_reason(void) { return last_error ? atomic_strerror(last_error) : "unknown error"; }

static int open_file(atomic_file *af, const char *path);

int atomic_open_here(atomic_file *af, const char *path)
{
  struct stat lst;
  if (lstat(path, &lst) == 0 && S_ISLNK(lst.st_mode)) return failed(ATOMIC_ELINK);
  return atomic_open(af, path);
}

int atomic_open(atomic_file *af, const char *path) { return failed(open_file(af, path)); }

static int open_file(atomic_file *af, const char *path)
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
  snprintf(af->tmp, sizeof af->tmp, "%s.tmp.%ld", af->path, (long)getpid());
  af->slot = pend(af->tmp);
  if (af->slot < 0) return EMFILE;   /* more open at once than a signal could clean up: refused */
  af->fp = fopen(af->tmp, "w");
  if (!af->fp) {
    unpend(af->slot);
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
  unpend(af->slot);
  return failed(err);
}

void atomic_abort(atomic_file *af)
{
  if (af->fp) fclose(af->fp);
  af->fp = NULL;
  unlink(af->tmp);
  unpend(af->slot);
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
