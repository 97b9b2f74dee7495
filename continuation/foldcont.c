/* foldcont.c — natural continuation of a fold in a second parameter (see foldcont.h). */
#include "cont/foldcont.h"

#include <math.h>
#include <stdlib.h>
#include <string.h>

cont_foldcont_opts cont_foldcont_defaults(void)
{
  cont_foldcont_opts o;
  memset(&o, 0, sizeof o);
  o.k = -1;
  o.max_steps = 400;
  o.search_steps = 60;
  o.psi_tol = 1e-9;
  return o;
}

int cont_foldcont_run(cont_tracer *tr, const cont_located *first, const cont_foldcont_opts *o, double *reached)
{
  const cont_problem *p = cont_tracer_problem(tr);
  const int n = p->n, k = o->k;
  if ((!o->psi && (k < 0 || k >= n)) || !o->set || !(o->from != o->to) || o->max_steps < 0 || o->search_steps < 1 ||
      !(o->psi_tol > 0.0))
    return CONT_EINVAL;
  double *us = calloc(3 * (size_t)n, sizeof(double));
  cont_located cur, fold;
  const int ic = cont_located_init(&cur, p), ifo = cont_located_init(&fold, p);
  int rc = CONT_ENOMEM;
  double qcur = o->from;
  if (!us || ic || ifo) goto done;
  double *u0 = us, *u1 = us + n, *pred = u1 + n;   /* the last two folds, the prediction */
  double q0 = o->from, q1 = o->from;
  int have = 0;
  const double span = o->to - o->from;
  double dq = span / 50.0;
  cont_located_copy(&cur, first);
  for (long step = 0;; step++) {
    if (o->fold && (rc = o->fold(o->ctx, qcur, &cur)) != 0) goto done;
    q0 = q1;
    memcpy(u0, u1, sizeof(double) * n);
    q1 = qcur;
    memcpy(u1, cur.at.u, sizeof(double) * n);
    have++;
    if (qcur == o->to) {
      rc = CONT_OK;
      break;
    }
    if (step >= o->max_steps) {
      rc = CONT_CONTINUE;
      break;
    }
    /* next q; shrink the step until the fold is found again */
    int ok = 0;
    while (!ok && fabs(dq) > 1e-6 * fabs(span)) {
      const double qn = span > 0 ? fmin(qcur + dq, o->to) : fmax(qcur + dq, o->to);
      for (int j = 0; j < n; j++) pred[j] = have >= 2 ? u1[j] + (u1[j] - u0[j]) * (qn - q1) / (q1 - q0) : u1[j];
      o->set(o->ctx, qn);
      const int found = o->psi ? cont_zero_near(tr, pred, cur.chord, o->psi, o->ctx, o->psi_tol, o->search_steps, &fold)
                               : cont_fold_near(tr, pred, cur.chord, k, o->search_steps, &fold);
      if (found == CONT_OK && (!o->accept || o->accept(o->ctx, pred, &fold))) {
        ok = 1;
        cont_located_copy(&cur, &fold);
        qcur = qn;
        dq *= 1.3;
        if (fabs(dq) > fabs(span) / 10.0) dq = span / 10.0;
      } else {
        o->set(o->ctx, qcur);
        dq *= 0.5;
      }
    }
    if (!ok) {
      rc = CONT_ENOCONV;
      break;
    }
  }
done:
  if (reached) *reached = qcur;
  cont_located_free(&cur);
  cont_located_free(&fold);
  free(us);
  return rc;
}
