/* atomic.h — files that appear whole or not at all.
 *
 * atomic_open writes to a temporary file beside the target (NAME.tmp.PID);
 * atomic_commit flushes, syncs and renames it over the target; atomic_abort
 * removes it.  A SIGINT or SIGTERM while files are open removes every
 * temporary file before the program dies.  Only a regular file (or a new
 * path) is replaced: a directory, a device or a FIFO is refused; a symbolic
 * link to a regular file keeps the link and replaces what it points to.
 * What a kill -9 leaves behind, the next run of that output removes
 * (atomic_clean_dir). */
#ifndef BALLOON_FILES_ATOMIC_H
#define BALLOON_FILES_ATOMIC_H

#include <stdio.h>

typedef struct {
  FILE *fp;
  char path[4096];
  char tmp[4096 + 32];
  int slot;                 /* its place among the temporaries a signal removes */
} atomic_file;

/* The errors atomic_open returns for a path that is not a regular file,
 * and atomic_open_here for a link. */
enum { ATOMIC_ENOTREG = -1, ATOMIC_ELINK = -2 };

int atomic_open(atomic_file *af, const char *path);   /* 0, errno or ATOMIC_ENOTREG */
/* The same for a name the command chose inside the user's folder
 * (series.csv in --out DIR): a symbolic link there is refused, not
 * followed (ATOMIC_ELINK), so that nothing lands outside the folder. */
int atomic_open_here(atomic_file *af, const char *path);
int atomic_commit(atomic_file *af);                   /* 0 or errno */
void atomic_abort(atomic_file *af);

/* A temporary file written by someone else (PLplot's pictures) that a
 * signal must remove too, until it is renamed (tmp NULL: none). */
void atomic_pending(const char *tmp);

/* strerror, and ATOMIC_ENOTREG's own words. */
const char *atomic_strerror(int err);

/* The words of the last open's or commit's failure ("No space left on
 * device"): for the message of a writer that returns only −1. */
const char *atomic_last_reason(void);

/* Remove the temporaries (NAME.tmp.PID, NAME.tmp.PID.EXT) that killed runs
 * left in dir: those whose process is gone, or all of them when all is set
 * (the caller holds the folder's lock).  Returns how many it removed. */
int atomic_clean_dir(const char *dir, int all);

#endif
