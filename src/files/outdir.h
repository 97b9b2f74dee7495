/* outdir.h — the folders and files a run writes into, checked before any
 * work: made if missing, written to once (a probe, so that a read-only
 * file system or a file in the way is found now, not after an hour's
 * computation), the temporaries of killed runs removed, nothing followed
 * out of the folder by a symbolic link, and one run at a time (a lock).
 * Each check returns 0, or −1 with one line in why ("OPT: cannot …",
 * naming the option, the path and the reason) for the program to say. */
#ifndef BALLOON_FILES_OUTDIR_H
#define BALLOON_FILES_OUTDIR_H

#include <stddef.h>

/* mkdir -p: 0, or −1 with errno set. */
int outdir_make(const char *dir);

/* The output folder dir (given as option opt): made, writable, its stale
 * temporaries removed, and each of the NULL-terminated names it will hold
 * (names may be NULL) a regular file or absent, not a link. */
int outdir_check(const char *opt, const char *dir, const char *const *names, char *why, size_t len);

/* An output file: its folder writable, the path a regular file or absent
 * (a link to one counts as one). */
int outdir_check_file(const char *opt, const char *path, char *why, size_t len);

/* One run at a time in a folder: flock on DIR/.lock, held until the
 * process exits or *fd is closed (the folder in use by another run: said). */
int outdir_lock(const char *opt, const char *dir, int *fd, char *why, size_t len);

#endif
