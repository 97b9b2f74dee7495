/* shape_file.h — a disturbance's shape from CSV (`simulate --disturb-shape`,
 * the Python module's simulate(disturb_shape=PATH); libballoon's, not installed):
 * a header naming the columns s (the reference arclength, strictly
 * increasing) and any of dx, dy, dz (the displacement) and vx, vy, vz (the
 * velocity), in any order, then a row of numbers for each point.  Blank
 * lines are skipped; anything else (an unknown or repeated column, a
 * missing or extra field, a number that is not finite, s not increasing)
 * is refused with its line. */
#ifndef BALLOON_SHAPE_FILE_H
#define BALLOON_SHAPE_FILE_H

#include <stddef.h>

typedef struct {
  size_t n;                 /* points */
  double *s;
  double *d[3], *v[3];      /* NULL for an absent column (read as 0) */
} balloon_shape_table;

/* Parses len bytes of text (no terminating NUL needed).  0, or −1 with
 * why ("line N: ..." or a whole-file reason) and nothing to free. */
int balloon_shape_parse(const char *text, size_t len, balloon_shape_table *t, char *why, size_t whylen);

/* (a column's value between the points: balloon_shape_at, <balloon/motion.h>) */

void balloon_shape_table_free(balloon_shape_table *t);

/* The file at path read whole (at most 64 MB) and parsed.  0, or −1 with
 * why naming the file ("cannot read 'PATH': ...", "'PATH' is larger than
 * 64 MB", "PATH: line N: ...") and nothing to free. */
int balloon_shape_read(const char *path, balloon_shape_table *t, char *why, size_t whylen);

#endif
