/* outdir.c — output folders checked before any work (see outdir.h). */
#define _POSIX_C_SOURCE 200809L
#include "outdir.h"

#include <errno.h>
#include <fcntl.h>
#include <libgen.h>
#include <stdio.h>
#include <string.h>
#include <sys/file.h>
#include <sys/stat.h>
#include <unistd.h>

#include "atomic.h"

int outdir_make(const char *dir)
{
  char buf[4200];
  if (strlen(dir) >= sizeof buf) {
    errno = ENAMETOOLONG;
    return -1;
  }
  strcpy(buf, dir);
  /* each prefix made, or already a folder (a file in the way is ENOTDIR) */
  struct stat st;
  for (char *p = buf + 1;; p++)
    if (*p == '/' || *p == '\0') {
      const char c = *p;
      *p = '\0';
      if (mkdir(buf, 0777) != 0) {
        if (errno != EEXIST) return -1;
        if (stat(buf, &st) != 0) return -1;
        if (!S_ISDIR(st.st_mode)) {
          errno = ENOTDIR;
          return -1;
        }
      }
      if (!c) return 0;
      *p = c;
    }
}

/* dir can be written in (a probe file, made and removed), and what killed
 * runs left in it is removed; otherwise "OPT: cannot write TARGET:
 * reason" (TARGET as the caller names it) */
static int writable(const char *opt, const char *dir, const char *target, char *why, size_t len)
{
  char probe[4300];
  snprintf(probe, sizeof probe, "%s/.balloon-probe.%ld", dir, (long)getpid());
  int fd = open(probe, O_WRONLY | O_CREAT | O_EXCL, 0600);
  if (fd < 0) {
    snprintf(why, len, "%s: cannot write %s: %s", opt, target, strerror(errno));
    return -1;
  }
  close(fd);
  unlink(probe);
  atomic_clean_dir(dir, 0);
  return 0;
}

/* path is a regular file or absent (a link to one counts as one) */
static int regular_or_absent(const char *opt, const char *path, char *why, size_t len)
{
  struct stat st;
  if (stat(path, &st) == 0 ? !S_ISREG(st.st_mode) : lstat(path, &st) == 0) {
    snprintf(why, len, "%s: cannot write '%s': %s", opt, path, atomic_strerror(ATOMIC_ENOTREG));
    return -1;
  }
  return 0;
}

int outdir_check(const char *opt, const char *dir, const char *const *names, char *why, size_t len)
{
  if (outdir_make(dir) != 0) {
    snprintf(why, len, "%s: cannot create '%s': %s", opt, dir, strerror(errno));
    return -1;
  }
  char target[4300];
  snprintf(target, sizeof target, "in '%s'", dir);
  if (writable(opt, dir, target, why, len) != 0) return -1;
  for (; names && *names; names++) {
    char path[4300];
    snprintf(path, sizeof path, "%s/%s", dir, *names);
    /* a name the command writes is not followed out of the folder */
    struct stat lst;
    if (lstat(path, &lst) == 0 && S_ISLNK(lst.st_mode)) {
      snprintf(why, len, "%s: '%s' is a symbolic link: not followed (the command writes its own files in %s only); "
               "remove it", opt, path, dir);
      return -1;
    }
    if (regular_or_absent(opt, path, why, len) != 0) return -1;
  }
  return 0;
}

int outdir_check_file(const char *opt, const char *path, char *why, size_t len)
{
  if (regular_or_absent(opt, path, why, len) != 0) return -1;
  char copy[4300], target[4300];
  snprintf(copy, sizeof copy, "%s", path);
  snprintf(target, sizeof target, "'%s'", path);
  return writable(opt, dirname(copy), target, why, len);
}

int outdir_lock(const char *opt, const char *dir, int *fd, char *why, size_t len)
{
  char path[4300];
  snprintf(path, sizeof path, "%s/.lock", dir);
  *fd = open(path, O_RDWR | O_CREAT | O_CLOEXEC, 0666);
  if (*fd < 0) {
    snprintf(why, len, "%s: cannot write '%s': %s", opt, path, strerror(errno));
    return -1;
  }
  if (flock(*fd, LOCK_EX | LOCK_NB) != 0) {
    snprintf(why, len, "%s: '%s' is in use by another run (its lock %s is held); wait for it, or give another %s",
             opt, dir, path, opt);
    close(*fd);
    *fd = -1;
    return -1;
  }
  return 0;
}
