/* test_trace_object.c — the trace object (balloon/trace.h): refusals
 * that name the field at fault, the drag-free curve's fold in p_e
 * (11.724888 at Δ0 ≈ −0.3827, docs/continuation.md) within its stated
 * error, a loop the caller drives giving the rows of one call to the
 * last bit, an observer that stops it, a loose path's rows refined onto
 * the tight curve, and a model parameter continued with p_e held. */
#include "check.h"

#include <string.h>

#include "balloon/balloon.h"

static balloon_solver *solver(double dn, double rtol)
{
  balloon_model m;
  balloon_model_default(&m);
  m.dn = dn;
  balloon_solver *s = balloon_solver_create(&m, BALLOON_SENS_AUTO);
  assert_non_null(s);
  assert_ok(balloon_solver_set_tolerances(s, rtol, 1e-2 * rtol, 0.0));
  return s;
}

static const balloon_trace_spec drag_free = {.axis = BALLOON_TRACE_DELTA0, .from = -0.7, .to = 0.0};

static void refused(void **state)
{
  (void)state;
  balloon_solver *s = solver(0.0, 1e-8);
  int st = 0;
  const char *why = NULL;
  balloon_trace_spec sp = drag_free;
  sp.to = sp.from;
  assert_null(balloon_trace_create(s, &sp, NULL, NULL, &st, &why));
  assert_int_equal(st, BALLOON_EINVAL);
  assert_non_null(strstr(why, "from"));
  sp = drag_free;
  sp.to = 1.5;
  assert_null(balloon_trace_create(s, &sp, NULL, NULL, &st, &why));
  assert_non_null(strstr(why, "delta0 < 1"));
  balloon_trace_opts o = balloon_trace_defaults();
  o.h0 = 2.0;   /* above h_max */
  assert_null(balloon_trace_create(s, &drag_free, &o, NULL, &st, &why));
  assert_non_null(strstr(why, "h0"));
  o = balloon_trace_defaults();
  o.stability = 1;
  o.path_rtol = 1e-5;
  assert_null(balloon_trace_create(s, &drag_free, &o, NULL, &st, &why));
  assert_non_null(strstr(why, "stability"));
  sp = (balloon_trace_spec){.axis = BALLOON_TRACE_MODEL, .q = BALLOON_DN, .from = 0, .to = 1, .hold = BALLOON_FIX_L0,
                            .held = 8};
  balloon_solver_model(s)->kind = BALLOON_KIND_PLANAR;   /* d_n cannot be continued on the planar model */
  assert_null(balloon_trace_create(s, &sp, NULL, NULL, &st, &why));
  assert_non_null(strstr(why, "planar"));
  assert_null(balloon_trace_create(NULL, &drag_free, NULL, NULL, &st, &why));
  assert_int_equal(st, BALLOON_EINVAL);
  balloon_solver_free(s);
}

/* the first fold in p_e of a trace */
static const balloon_trace_special *fold_in(const balloon_trace *t, const char *parameter)
{
  for (size_t i = 0; i < balloon_trace_specials(t); i++) {
    const balloon_trace_special *sp = balloon_trace_special_at(t, i);
    if (sp->type == BALLOON_SPECIAL_FOLD && strcmp(sp->parameter, parameter) == 0) return sp;
  }
  return NULL;
}

static void drag_free_fold(void **state)
{
  (void)state;
  balloon_solver *s = solver(0.0, 1e-10);
  int st;
  balloon_trace *t = balloon_trace_create(s, &drag_free, NULL, NULL, &st, NULL);
  assert_non_null(t);
  assert_ok(balloon_trace_run(t));
  assert_int_equal(balloon_trace_end_of(t), BALLOON_TRACE_END_TARGET);
  assert_true(balloon_trace_end_complete(balloon_trace_end_of(t)));
  assert_close(balloon_trace_row_at(t, 0)->delta0, -0.7, 1e-12);
  assert_close(balloon_trace_reached(t), 0.0, 1e-9);
  const balloon_trace_special *f = fold_in(t, "pe");
  assert_non_null(f);
  assert_close(f->pe, 11.724888, 1e-6);
  assert_close(f->delta0, -0.3827, 1e-4);
  assert_true(f->error > 0.0 && f->error < 1e-8);
  /* self-convergence: the fold at rtol 1e-8 within its own stated error of this one */
  balloon_solver *s8 = solver(0.0, 1e-8);
  balloon_trace *t8 = balloon_trace_create(s8, &drag_free, NULL, NULL, NULL, NULL);
  assert_ok(balloon_trace_run(t8));
  const balloon_trace_special *f8 = fold_in(t8, "pe");
  assert_non_null(f8);
  assert_close(f8->pe, f->pe, f8->error);
  assert_true(f8->error > f->error);
  balloon_trace_free(t8);
  balloon_solver_free(s8);
  assert_true(isnan(f->q));
  assert_true(f->row < balloon_trace_rows(t));
  /* the row nearest it is near */
  assert_close(balloon_trace_row_at(t, f->row)->pe, f->pe, 0.2);
  /* every row on the first branch, each with a profile and p_e's error bound */
  for (size_t i = 0; i < balloon_trace_rows(t); i++) {
    const balloon_trace_row *r = balloon_trace_row_at(t, i);
    assert_int_equal(r->branch, 0);
    assert_true(isfinite(r->lambda_e) && r->lambda_e > 1.0);
    assert_close(r->pe_error, 100.0 * 1e-10 * r->pe, 1e-15 * r->pe);
  }
  assert_null(balloon_trace_row_at(t, balloon_trace_rows(t)));
  const balloon_trace_cost c = balloon_trace_cost_of(t);
  assert_true(c.evaluations > 0 && c.seconds > 0.0 && c.path_rtol == 1e-10 && c.lost_path_rtol == 0.0);
  balloon_trace_free(t);
  balloon_solver_free(s);
}

static void iterate_equals_run(void **state)
{
  (void)state;
  balloon_solver *s = solver(0.0, 1e-8);
  balloon_trace *a = balloon_trace_create(s, &drag_free, NULL, NULL, NULL, NULL);
  balloon_trace *b = balloon_trace_create(s, &drag_free, NULL, NULL, NULL, NULL);
  assert_non_null(a);
  assert_non_null(b);
  assert_ok(balloon_trace_run(a));
  assert_int_equal(balloon_trace_iterate(b), BALLOON_EINVAL);   /* not started */
  assert_ok(balloon_trace_start_run(b));
  assert_int_equal(balloon_trace_rows(b), 1);
  long steps = 0;
  int rc;
  while ((rc = balloon_trace_iterate(b)) == CONT_CONTINUE) steps++;
  assert_ok(rc);
  assert_true(steps > 3);
  assert_int_equal(balloon_trace_rows(a), balloon_trace_rows(b));
  for (size_t i = 0; i < balloon_trace_rows(a); i++)
    assert_memory_equal(balloon_trace_row_at(a, i), balloon_trace_row_at(b, i), sizeof(balloon_trace_row));
  assert_int_equal(balloon_trace_specials(a), balloon_trace_specials(b));
  for (size_t i = 0; i < balloon_trace_specials(a); i++)
    assert_close(balloon_trace_special_at(a, i)->pe, balloon_trace_special_at(b, i)->pe, 0.0);
  assert_ok(balloon_trace_iterate(b));   /* ended: stays ended */
  balloon_trace_free(a);
  balloon_trace_free(b);
  balloon_solver_free(s);
}

static int stop_at_six(void *ctx, const balloon_trace *t, size_t i)
{
  (void)t;
  ++*(int *)ctx;
  return i == 5;
}

static void observer_stops(void **state)
{
  (void)state;
  balloon_solver *s = solver(0.0, 1e-8);
  int calls = 0;
  const balloon_trace_observer obs = {stop_at_six, NULL, &calls};
  balloon_trace *t = balloon_trace_create(s, &drag_free, NULL, &obs, NULL, NULL);
  assert_ok(balloon_trace_run(t));
  assert_int_equal(balloon_trace_end_of(t), BALLOON_TRACE_END_STOPPED);
  assert_false(balloon_trace_end_complete(balloon_trace_end_of(t)));
  assert_string_equal(balloon_trace_end_name(BALLOON_TRACE_END_STOPPED), "stopped");
  assert_int_equal(balloon_trace_rows(t), 6);
  assert_int_equal(calls, 6);
  balloon_trace_free(t);
  balloon_solver_free(s);
}

static void loose_path(void **state)
{
  (void)state;
  balloon_solver *s = solver(0.0, 1e-10);
  balloon_trace_opts o = balloon_trace_defaults();
  o.path_rtol = 1e-5;
  o.threads = 2;
  balloon_trace *t = balloon_trace_create(s, &drag_free, &o, NULL, NULL, NULL);
  balloon_trace *tight = balloon_trace_create(s, &drag_free, NULL, NULL, NULL, NULL);
  assert_ok(balloon_trace_run(t));
  assert_ok(balloon_trace_run(tight));
  const balloon_trace_cost c = balloon_trace_cost_of(t);
  assert_true(c.path_rtol == 1e-5 && c.refine_shots > 0);
  const balloon_trace_special *f = fold_in(t, "pe"), *g = fold_in(tight, "pe");
  assert_non_null(f);
  assert_non_null(g);
  assert_close(f->pe, g->pe, f->error + g->error);
  /* every row is on the tight curve: its profile there, p_e's bound includes its correction */
  for (size_t i = 0; i < balloon_trace_rows(t); i++) {
    const balloon_trace_row *r = balloon_trace_row_at(t, i);
    assert_true(isfinite(r->lambda_e) && isfinite(r->r_max));
    assert_true(r->pe_error >= 100.0 * 1e-10 * r->pe);
  }
  balloon_trace_free(t);
  balloon_trace_free(tight);
  balloon_solver_free(s);
}

static void model_parameter(void **state)
{
  (void)state;
  balloon_solver *s = solver(0.0, 1e-8);
  const balloon_trace_spec sp = {.axis = BALLOON_TRACE_MODEL, .q = BALLOON_GAMMA, .from = 33, .to = 40,
                                 .hold = BALLOON_FIX_PE, .held = 15, .has_delta0_guess = 1, .delta0_guess = -0.676};
  balloon_trace *t = balloon_trace_create(s, &sp, NULL, NULL, NULL, NULL);
  assert_non_null(t);
  assert_ok(balloon_trace_run(t));
  assert_int_equal(balloon_trace_end_of(t), BALLOON_TRACE_END_TARGET);
  assert_string_equal(balloon_trace_param_name(t), "gamma");
  assert_close(balloon_trace_row_at(t, 0)->q, 33.0, 1e-12);
  assert_close(balloon_trace_reached(t), 40.0, 1e-6);
  for (size_t i = 0; i < balloon_trace_rows(t); i++) assert_close(balloon_trace_row_at(t, i)->pe, 15.0, 1e-6);
  /* the caller's solver is untouched: γ stays 33 */
  assert_close(balloon_solver_model(s)->gamma, 33.0, 0.0);
  balloon_trace_free(t);
  balloon_solver_free(s);
}

int main(void)
{
  const struct CMUnitTest tests[] = {
    cmocka_unit_test(refused),
    cmocka_unit_test(drag_free_fold),
    cmocka_unit_test(iterate_equals_run),
    cmocka_unit_test(observer_stops),
    cmocka_unit_test(loose_path),
    cmocka_unit_test(model_parameter),
  };
  return cmocka_run_group_tests(tests, NULL, NULL);
}
