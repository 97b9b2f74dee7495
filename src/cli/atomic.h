/* atomic.h — files that appear whole or not at all.
 *
 * atomic_open writes to a temporary file beside the target; atomic_commit
 * flushes, syncs and renames it over the target; atomic_abort removes it.
 * A SIGINT or SIGTERM while a file is open removes the temporary file
 * before the program dies, so an interrupted run leaves nothing behind. */
#ifndef BALLOON_CLI_ATOMIC_H
#define BALLOON_CLI_ATOMIC_H

#include <stdio.h>

typedef struct {
  FILE *fp;
  char path[4096];
  char tmp[4096 + 32];
} atomic_file;

int atomic_open(atomic_file *af, const char *path);   /* 0 or errno */
int atomic_commit(atomic_file *af);                   /* 0 or errno */
void atomic_abort(atomic_file *af);

#endif
