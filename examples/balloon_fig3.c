/* balloon_fig3.c — the trace object from an install: the paper's Fig. 3
 * drag curve (γ = 33, h = 10, d_n = 1, b = 0, Λ = 2) traced in Δ0 from
 * −0.8 to 0.45 with the stability of every row, as `balloon trace --param
 * delta0 --from -0.8 --to 0.45 --dn 1 --Lambda 2 --stability` does (NULL
 * options are its defaults): its folds and stability changes printed as
 * one JSON object, a line each, and checked: the straight string's end is stable,
 * the trace reaches Δ0 = 0.45, and at every fold in Δ0 (where l0 turns
 * back) a real eigenvalue crosses zero, so a real stability change lies
 * there within the two errors.
 *   cc balloon_fig3.c $(pkg-config --cflags --libs balloon) */
#include <balloon/balloon.h>
#include <math.h>
#include <stdio.h>
#include <string.h>

int main(void)
{
  balloon_model m;
  balloon_model_default(&m);
  m.dn = 1.0;
  m.lambda_mode = BALLOON_LAMBDA_FIXED;
  m.Lambda = 2.0;
  balloon_solver *s = balloon_solver_create(&m, BALLOON_SENS_AUTO);   /* rtol 1e-8, atol 1e-10: the command line's */
  if (!s) return 1;
  const balloon_trace_spec spec = {.axis = BALLOON_TRACE_DELTA0, .from = -0.8, .to = 0.45};
  balloon_trace_opts o = balloon_trace_defaults();
  o.stability = 1;
  int status;
  const char *why;
  balloon_trace *t = balloon_trace_create(s, &spec, &o, NULL, &status, &why);
  balloon_solver_free(s);
  if (!t) {
    fprintf(stderr, "balloon_trace_create: %s (%s)\n", balloon_strerror(status), why ? why : "");
    return 1;
  }
  if ((status = balloon_trace_run(t)) != BALLOON_OK) {
    fprintf(stderr, "balloon_trace_run: %s\n", balloon_strerror(status));
    balloon_trace_free(t);
    return 1;
  }
  int changes = 0, ok = 1;
  printf("{\"special\": [\n");
  for (size_t i = 0; i < balloon_trace_specials(t); i++) {
    const balloon_trace_special *sp = balloon_trace_special_at(t, i);
    const char *sep = i + 1 < balloon_trace_specials(t) ? "," : "";
    if (sp->type == BALLOON_SPECIAL_STABILITY_CHANGE) {
      printf("  {\"type\": \"%s\", \"kind\": \"%s\", \"delta0\": %.17g, \"pe\": %.17g, \"error\": %.3g, "
             "\"unstable\": [%d, %d], \"frequency\": %.17g}%s\n",
             balloon_special_type_name(sp->type), balloon_change_kind_name(sp->kind), sp->delta0, sp->pe,
             sp->error, sp->unstable_before, sp->unstable_after, sp->frequency, sep);
      changes++;
      continue;
    }
    printf("  {\"type\": \"%s\", \"parameter\": \"%s\", \"delta0\": %.17g, \"pe\": %.17g, \"error\": %.3g}%s\n",
           balloon_special_type_name(sp->type), sp->parameter, sp->delta0, sp->pe, sp->error, sep);
    if (sp->type != BALLOON_SPECIAL_FOLD || strcmp(sp->parameter, "delta0") != 0) continue;
    int real_there = 0;
    for (size_t j = 0; j < balloon_trace_specials(t); j++) {
      const balloon_trace_special *c = balloon_trace_special_at(t, j);
      real_there |= c->type == BALLOON_SPECIAL_STABILITY_CHANGE && c->kind == BALLOON_CHANGE_REAL &&
                    fabs(c->delta0 - sp->delta0) <= c->error + sp->error;
    }
    ok = ok && real_there;
  }
  const balloon_trace_row *first = balloon_trace_row_at(t, 0);
  const balloon_trace_end end = balloon_trace_end_of(t);
  printf("], \"rows\": %zu, \"end\": \"%s\", \"changes\": %d}\n", balloon_trace_rows(t),
         balloon_trace_end_name(end), changes);
  ok = ok && first->stability.stable && changes > 0 && balloon_trace_end_complete(end);
  balloon_trace_free(t);
  return ok ? 0 : 1;
}
