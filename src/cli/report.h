/* report.h — what `balloon` prints and writes: JSON records (libballoon's,
 * record.h) on stdout or into files, a shape as CSV, and a previous
 * solution read back as a guess. */
#ifndef BALLOON_CLI_REPORT_H
#define BALLOON_CLI_REPORT_H

#include <jansson.h>

#include "balloon/profile.h"
#include "balloon/solve.h"
#include "record.h"

/* Profile the solution (one sampled shot) and, if shape_path is not NULL,
 * write its shape atomically as CSV s,x,y,z,r,lambda,p.  Returns a
 * balloon_status; BALLOON_EIO when the file cannot be written. */
int report_profile(balloon_shooter *sh, const balloon_model *m, const balloon_shot *shot,
                   int points, const char *shape_path, balloon_profile *out);

/* Write JSON to path atomically (17 significant digits). 0 or −1. */
int report_write_json(const char *path, json_t *j);

/* Print JSON on stdout, 17 significant digits, then a newline: 0, or −1
 * when it could not all be written (said on stderr in cmd's name). */
int report_print(const char *cmd, json_t *j);

#endif
