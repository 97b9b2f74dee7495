/* report.h — what `balloon` prints and writes: a solution as JSON, its
 * shape as CSV, and a previous solution read back as a guess. */
#ifndef BALLOON_CLI_REPORT_H
#define BALLOON_CLI_REPORT_H

#include <jansson.h>

#include "balloon/profile.h"
#include "balloon/solve.h"

typedef struct {
  double rtol, atol;
  balloon_sens_method method;
  balloon_integrator integrator;
  balloon_clock clock;
  double seconds;          /* wall time of the solve */
  long fallbacks;          /* --method auto: quadrature shots that fell back to the ODE */
} report_meta;

/* Profile the solution (one sampled shot) and, if shape_path is not NULL,
 * write its shape atomically as CSV s,x,y,z,r,lambda,p.  Returns a
 * balloon_status; BALLOON_EIO when the file cannot be written. */
int report_profile(balloon_shooter *sh, const balloon_model *m, const balloon_shot *shot,
                   int points, const char *shape_path, balloon_profile *out);

/* The model's parameters as a JSON object (gamma, h, dn, b, Lambda —
 * "eyelet" or a number — and eyelet_radius), as solve, trace and folds
 * record them. */
json_t *report_parameters(const balloon_model *m);

json_t *report_solution(const balloon_model *m, const balloon_solution *sol,
                        const balloon_profile *pr, const report_meta *meta);

/* Read pe, alpha, beta, l0 from a JSON object (or the first of an array)
 * written by `balloon solve`.  0 on success, else a message in err. */
int report_read_guess(const char *path, balloon_shot *shot, char *err, size_t errlen);

/* Write JSON to path atomically (17 significant digits). 0 or −1. */
int report_write_json(const char *path, json_t *j);

/* Print JSON on stdout, 17 significant digits, then a newline. */
int report_print(json_t *j);

#endif
