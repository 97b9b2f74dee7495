/* test_jacobian.c — every exact derivative against central differences:
 * the right-hand sides' directional derivatives, and the shot's forward
 * sensitivities (both integration methods) for planar and drag, virgin
 * and softened, Λ fixed (crossed inside the string) and Λ = λ_e. */
#include "check.h"

#include <string.h>

#include "balloon/shoot.h"
#include "balloon/status.h"
#include "rhs.h"
#include "scenes.h"


/* ---- right-hand side ---------------------------------------------------- */

static void rhs_at(balloon_rhs *rhs, const double *y, double *f)
{
  balloon_local loc;
  assert_ok(balloon_rhs_eval(rhs, y, &loc, f));
}

/* (∂f/∂y)S against a central difference of f along S, at states on and off
 * the string, including the start r = (0, 0, h) where v = n = 0 */
static void rhs_directional(void **state)
{
  (void)state;
  for (int c = 0; c < NSCENES; c++) {
    balloon_model m;
    model_of(&scenes[c], &m);
    const int n = balloon_model_states(&m);
    balloon_rhs rhs = {&m, balloon_model_material(&m, scenes[c].shot.pe), 0.0, 0.0, 0.0};
    double p_L = rhs.mat.p_Lambda;
    const double ys6[3][6] = {{0, 0, 10, 3.0, 0.5, -12.0}, {0.8, -0.3, 5, 2.0, 1.0, -9.0},
                              {-0.4, 0.9, 2, -4.0, 2.0, -5.0}};
    for (int k = 0; k < 3; k++) {
      double y[6];
      if (n == 4) { y[0] = ys6[k][0]; y[1] = ys6[k][2]; y[2] = ys6[k][3]; y[3] = ys6[k][5]; }
      else memcpy(y, ys6[k], sizeof y);
      double p = n == 4 ? hypot(y[2], y[3]) : sqrt(y[3] * y[3] + y[4] * y[4] + y[5] * y[5]);
      if (p_L > 0 && fabs(p - p_L) < 0.02 * p_L) continue;    /* not across the kink */
      for (int dir = 0; dir < n; dir++) {
        double S[6] = {0}, dS[6], fp[6], fm[6], yp[6], ym[6];
        S[dir] = 1.0;
        balloon_local loc;
        assert_ok(balloon_rhs_eval(&rhs, y, &loc, NULL));
        balloon_param_dir none = {0, 0, 0, 0};
        balloon_rhs_direction(&rhs, &loc, y, S, &none, dS);
        double e = 1e-6;
        memcpy(yp, y, sizeof yp); memcpy(ym, y, sizeof ym);
        yp[dir] += e; ym[dir] -= e;
        rhs_at(&rhs, yp, fp);
        rhs_at(&rhs, ym, fm);
        /* at n = 0 the drag |n|n is C¹ but not C², so the difference is O(e) there */
        for (int i = 0; i < n; i++) assert_close(dS[i], (fp[i] - fm[i]) / (2 * e), 2e-6 * (1 + fabs(dS[i])));
      }
    }
  }
}

/* D²f[a, b] (state and Λ) against a central difference of the directional
 * derivative (∂f/∂y)a + f_Λ a_Λ along b */
static void rhs_second(void **state)
{
  (void)state;
  for (int c = 0; c < NSCENES; c++) {
    balloon_model m;
    model_of(&scenes[c], &m);
    const int n = balloon_model_states(&m);
    balloon_material mat = balloon_model_material(&m, scenes[c].shot.pe);
    const double ys6[2][6] = {{0.8, -0.3, 5, 2.0, 1.0, -9.0}, {-0.4, 0.9, 2, -4.0, 2.0, -5.0}};
    const double a6[6] = {0.3, -0.2, 0.5, 0.7, -0.4, 0.2}, b6[6] = {-0.1, 0.6, 0.2, -0.3, 0.5, 0.8};
    for (int k = 0; k < 2; k++) {
      double y[6], a[6], b[6];
      const int pack[4] = {0, 2, 3, 5};
      for (int i = 0; i < n; i++) {
        y[i] = n == 4 ? ys6[k][pack[i]] : ys6[k][i];
        a[i] = n == 4 ? a6[pack[i]] : a6[i];
        b[i] = n == 4 ? b6[pack[i]] : b6[i];
      }
      double p = n == 4 ? hypot(y[2], y[3]) : sqrt(y[3] * y[3] + y[4] * y[4] + y[5] * y[5]);
      if (m.b > 0 && fabs(p - mat.p_Lambda) < 0.05 * mat.p_Lambda) continue;
      /* directions in the state, Λ, γ, (with drag) d_n and (softened) b */
      const double am = 0.4, bm = -0.7, ag = 0.3, bg = -1.1;
      const double adn = n == 6 ? 0.6 : 0.0, bdn = n == 6 ? -0.8 : 0.0;
      const double ab = m.b > 0 ? 0.5 : 0.0, bb = m.b > 0 ? -0.9 : 0.0;
      balloon_rhs rhs = {&m, mat, 0.0, 0.0, 0.0};
      balloon_local loc;
      assert_ok(balloon_rhs_eval(&rhs, y, &loc, NULL));
      double d2[6];
      balloon_rhs_second(&rhs, &loc, y, a, (balloon_param_dir){.gamma = ag, .b = ab, .Lambda = am, .dn = adn}, b,
                         (balloon_param_dir){.gamma = bg, .b = bb, .Lambda = bm, .dn = bdn}, d2);
      double e = 1e-6, fp[6], fm[6];
      for (int sgn = -1; sgn <= 1; sgn += 2) {
        double yy[6];
        for (int i = 0; i < n; i++) yy[i] = y[i] + sgn * e * b[i];
        balloon_model m2 = m;
        m2.dn += sgn * e * bdn;
        balloon_rhs r2 = {&m2, mat, 0.0, 0.0, 0.0};
        balloon_material_init(&r2.mat, m.gamma + sgn * e * bg, m.b + sgn * e * bb, mat.Lambda + sgn * e * bm);
        balloon_local l2;
        assert_ok(balloon_rhs_eval(&r2, yy, &l2, NULL));
        balloon_param_dir term = {.gamma = ag, .b = ab, .Lambda = am, .dn = adn};
        balloon_rhs_direction(&r2, &l2, yy, a, &term, sgn < 0 ? fm : fp);
      }
      for (int i = 0; i < n; i++)
        if (!(fabs(d2[i] - (fp[i] - fm[i]) / (2 * e)) <= 1e-6 * (1 + fabs(d2[i]))))
          fail_msg("%s: D²f[%d] = %.12g, difference %.12g", scenes[c].name, i, d2[i], (fp[i] - fm[i]) / (2 * e));
    }
  }
}

/* ---- shots -------------------------------------------------------------- */

static void end_of(balloon_shooter *sh, const balloon_shot *shot, double r[3])
{
  balloon_shot_result res;
  int st = balloon_shoot(sh, shot, 0, &res);
  if (st != BALLOON_OK)
    fail_msg("shot failed: %s (p_e %.17g, alpha %.17g, l0 %.17g)", balloon_strerror(st), shot->pe, shot->alpha, shot->l0);
  memcpy(r, res.r, sizeof res.r);
}

/* perturb quantity q of (model, shot) by e */
static void perturb(balloon_model *m, balloon_shot *s, int q, double e)
{
  switch (q) {
  case BALLOON_PE: s->pe += e; break;
  case BALLOON_ALPHA: s->alpha += e; break;
  case BALLOON_BETA: s->beta += e; break;
  case BALLOON_GAMMA: m->gamma += e; break;
  case BALLOON_H: m->h += e; break;
  case BALLOON_DN: m->dn += e; break;
  case BALLOON_B: m->b += e; break;
  case BALLOON_LAMBDA: m->Lambda += e; break;
  default: s->l0 += e; break;       /* BALLOON_NSENS stands for l0 */
  }
}

static void check_shot(const scene *sc, balloon_sens_method method)
{
  /* the quadrature's derivatives are those of its own map, to round-off:
   * the central differences' O(e²) is all that is left */
  const double tol = method == BALLOON_SENS_QUADRATURE ? 2e-7 : 2e-6;
  balloon_model m;
  balloon_shot shot;
  balloon_shooter *sh = scene_shooter(sc, method, &m, &shot);
  balloon_shot_result res;
  unsigned all = 0xffu;
  int st = balloon_shoot(sh, &shot, all, &res);
  if (st != BALLOON_OK) fail_msg("%s: shot failed: %s", sc->name, balloon_strerror(st));

  for (int q = 0; q <= BALLOON_NSENS; q++) {
    if (q == BALLOON_BETA && balloon_model_planar(&m)) continue;
    if (q == BALLOON_DN && balloon_model_planar(&m)) continue;
    if (q == BALLOON_LAMBDA && m.lambda_mode == BALLOON_LAMBDA_EYELET) continue;
    double e = 1e-4 * (q == BALLOON_PE ? shot.pe : q == BALLOON_GAMMA ? m.gamma : 1.0);
    double rp[3], rm[3], fd[3], r0[3];
    /* ∂/∂b at b = 0 is one-sided (b cannot be negative): second order
     * forward difference from r(0), r(e), r(2e) */
    const int one_sided = q == BALLOON_B && m.b == 0.0;
    /* the quadrature at b = e, 2e with Λ = λ_e: the softening's layer at the
     * eyelet is O(b) wide in its phase, past its nodes at rtol 1e-12 (a
     * failed shot, docs/model.md); its ∂/∂b at b = 0 is checked against the
     * variational sensitivities in test_quadrature.c */
    if (one_sided && method == BALLOON_SENS_QUADRATURE) continue;
    balloon_model mp = m, mm = m;
    balloon_shot sp = shot, sm = shot;
    perturb(&mp, &sp, q, e);
    perturb(&mm, &sm, q, one_sided ? 2 * e : -e);
    balloon_shooter *shp = balloon_shooter_create(&mp, method), *shm = balloon_shooter_create(&mm, method);
    balloon_shooter_set_tolerances(shp, 1e-12, 1e-14);
    balloon_shooter_set_tolerances(shm, 1e-12, 1e-14);
    end_of(shp, &sp, rp);
    end_of(shm, &sm, rm);
    end_of(sh, &shot, r0);
    balloon_shooter_free(shp);
    balloon_shooter_free(shm);
    const double *exact = q == BALLOON_NSENS ? res.slope : res.dr[q];
    double scale = 0.0;
    for (int i = 0; i < 3; i++) {
      fd[i] = one_sided ? (4 * rp[i] - 3 * r0[i] - rm[i]) / (2 * e) : (rp[i] - rm[i]) / (2 * e);
      scale = fmax(scale, fabs(fd[i]));
    }
    for (int i = 0; i < 3; i++)
      if (!(fabs(exact[i] - fd[i]) <= tol * (scale + 1e-3)))
        fail_msg("%s (%s): d r_%d / d q%d: exact %.12g, central difference %.12g", sc->name,
                 balloon_sens_method_name(method), i, q, exact[i], fd[i]);
  }
  balloon_shooter_free(sh);
}

static void shot_sensitivities_variational(void **state)
{
  (void)state;
  for (int c = 0; c < NSCENES; c++) check_shot(&scenes[c], BALLOON_SENS_VARIATIONAL);
}

static void shot_sensitivities_cvodes(void **state)
{
  (void)state;
  for (int c = 0; c < NSCENES; c++) check_shot(&scenes[c], BALLOON_SENS_CVODES);
}

/* the quadrature method, drag-free scenes only (each planar scene, and the
 * virgin one also by b from b = 0) */
static void shot_sensitivities_quadrature(void **state)
{
  (void)state;
  for (int c = 0; c < NSCENES; c++) {
    balloon_model m;
    model_of(&scenes[c], &m);
    if (balloon_model_planar(&m)) check_shot(&scenes[c], BALLOON_SENS_QUADRATURE);
  }
}

/* the two methods integrate the same equations: they agree to tolerance */
static void methods_agree(void **state)
{
  (void)state;
  for (int c = 0; c < NSCENES; c++) {
    balloon_model m;
    model_of(&scenes[c], &m);
    balloon_shooter *a = balloon_shooter_create(&m, BALLOON_SENS_VARIATIONAL);
    balloon_shooter *b = balloon_shooter_create(&m, BALLOON_SENS_CVODES);
    balloon_shooter_set_tolerances(a, 1e-11, 1e-13);
    balloon_shooter_set_tolerances(b, 1e-11, 1e-13);
    balloon_shot_result ra, rb;
    unsigned mask = BALLOON_SENS_BIT(BALLOON_PE) | BALLOON_SENS_BIT(BALLOON_ALPHA)
                  | BALLOON_SENS_BIT(BALLOON_GAMMA);
    assert_ok(balloon_shoot(a, &scenes[c].shot, mask, &ra));
    assert_ok(balloon_shoot(b, &scenes[c].shot, mask, &rb));
    for (int i = 0; i < 3; i++) {
      assert_close(ra.r[i], rb.r[i], 1e-8);
      assert_close(ra.dr[BALLOON_ALPHA][i], rb.dr[BALLOON_ALPHA][i], 1e-7);
      assert_close(ra.dr[BALLOON_GAMMA][i], rb.dr[BALLOON_GAMMA][i], 1e-7);
    }
    balloon_shooter_free(a);
    balloon_shooter_free(b);
  }
}

int main(void)
{
  const struct CMUnitTest tests[] = {
    cmocka_unit_test(rhs_directional),
    cmocka_unit_test(rhs_second),
    cmocka_unit_test(shot_sensitivities_variational),
    cmocka_unit_test(shot_sensitivities_cvodes),
    cmocka_unit_test(shot_sensitivities_quadrature),
    cmocka_unit_test(methods_agree),
  };
  return cmocka_run_group_tests(tests, NULL, NULL);
}
