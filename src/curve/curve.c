/* curve.c — balloons as a cont_problem (see curve.h). */
#include "balloon/curve.h"

#include <math.h>
#include <stdlib.h>
#include <string.h>

#include "balloon/status.h"
#include "multishoot.h"

struct balloon_curve {
  balloon_solver *s;        /* its own (balloon_solver_clone) */
  balloon_param q;
  balloon_fix fix;
  double fixed_value;
  balloon_curve_layout at;
  cont_problem problem;
  const char *names[BALLOON_CURVE_MAX_N];
  /* the last profile, keyed by u */
  double prof_u[BALLOON_CURVE_MAX_N];
  balloon_profile prof;
  int prof_valid;
  int sampled_residuals;   /* residual-only evaluations also take the profile */
  /* multiple shooting: the segments' system (unknowns: the launch's, then
   * the interior states) and its pattern; NULL for single shooting */
  balloon_multishoot *ms;
  cont_pattern pattern;
  int segments;            /* 1: single shooting */
};

/* the model parameters a curve continues, by name */
static const struct { balloon_param q; const char *name; } param_names[] = {
  {BALLOON_GAMMA, "gamma"}, {BALLOON_H, "h"}, {BALLOON_DN, "dn"}, {BALLOON_B, "b"}, {BALLOON_LAMBDA, "Lambda"},
  {BALLOON_EYELET_RADIUS, "eyelet-radius"},
};

int balloon_param_of(const char *name)
{
  for (size_t k = 0; k < sizeof param_names / sizeof *param_names; k++)
    if (strcmp(name, param_names[k].name) == 0) return param_names[k].q;
  return BALLOON_NONE;
}

int balloon_param_range_check(balloon_param q, double from, double to, const char **why)
{
  if (!*balloon_param_name(q)) *why = "q";
  else if (!(isfinite(from) && isfinite(to)) || from == to) *why = "from, to";
  else return BALLOON_OK;
  return BALLOON_EINVAL;
}

int balloon_model_continued(balloon_model *m, balloon_param q, double from, const char **why)
{
  if (q == BALLOON_DN) m->kind = BALLOON_KIND_DRAG;   /* the 6-state model all along */
  double *slot = balloon_param_slot(m, q);
  if (slot) *slot = from;
  return balloon_model_check(m, why);
}

const char *balloon_param_name(balloon_param q)
{
  for (size_t k = 0; k < sizeof param_names / sizeof *param_names; k++)
    if (param_names[k].q == q) return param_names[k].name;
  return "";
}

double *balloon_param_slot(balloon_model *m, balloon_param q)
{
  switch (q) {
  case BALLOON_GAMMA: return &m->gamma;
  case BALLOON_H: return &m->h;
  case BALLOON_DN: return &m->dn;
  case BALLOON_B: return &m->b;
  case BALLOON_LAMBDA: return &m->Lambda;
  case BALLOON_EYELET_RADIUS: return &m->eyelet_radius;
  case BALLOON_NONE: case BALLOON_PE: case BALLOON_ALPHA: case BALLOON_BETA: break;
  }
  return NULL;
}

/* the sensitivity a shot takes for q (−1: none; the eyelet radius only
 * moves the target) */
static int sens_of_param(balloon_param q) { return q >= BALLOON_GAMMA && q < BALLOON_NSENS ? (int)q : -1; }

void balloon_curve_unpack(const balloon_curve *c, const double *u, balloon_shot *shot)
{
  shot->pe = u[c->at.pe];
  shot->alpha = u[c->at.alpha];
  shot->beta = c->at.beta >= 0 ? u[c->at.beta] : 0.0;
  shot->l0 = u[c->at.l0];
}

void balloon_curve_shot_at(balloon_curve *c, const double *u, balloon_shot *shot)
{
  balloon_curve_unpack(c, u, shot);
  if (c->at.q >= 0) *balloon_param_slot(balloon_solver_model(c->s), c->q) = u[c->at.q];
}

int balloon_curve_pack(const balloon_curve *c, const balloon_shot *shot, double *u)
{
  /* multiple shooting: the launch and the interior states of a sampled shot */
  if (c->ms) return balloon_multishoot_guess(c->ms, shot, u);
  u[c->at.pe] = shot->pe;
  u[c->at.alpha] = shot->alpha;
  if (c->at.beta >= 0) u[c->at.beta] = shot->beta;
  u[c->at.l0] = shot->l0;
  if (c->at.q >= 0) u[c->at.q] = *balloon_param_slot(balloon_solver_model(c->s), c->q);
  return BALLOON_OK;
}

/* the last sample of a sampled shot is its end, s = l0 */
static int keep_end(void *ctx, const balloon_sample *smp)
{
  balloon_shot_result *end = ctx;
  memcpy(end->r, smp->r, sizeof end->r);
  memcpy(end->T, smp->T, sizeof end->T);
  end->s_end = smp->s;
  return 0;
}

static int curve_fdf(const double *u, double *F, double *J, void *params)
{
  balloon_curve *c = params;
  const int n = c->problem.n, m = n - 1;
  balloon_shot shot;
  balloon_curve_shot_at(c, u, &shot);
  const balloon_model *model = balloon_solver_model(c->s);
  if (!(shot.pe > 0.0) || !(shot.l0 > 0.0) || balloon_model_check(model, NULL) != BALLOON_OK) return 1;
  unsigned mask = 0;
  int qs = sens_of_param(c->q);
  if (J) {
    mask = BALLOON_SENS_BIT(BALLOON_PE) | BALLOON_SENS_BIT(BALLOON_ALPHA);
    if (c->at.beta >= 0) mask |= BALLOON_SENS_BIT(BALLOON_BETA);
    if (qs >= 0) mask |= BALLOON_SENS_BIT(qs);
  }
  balloon_shot_result res;
  if (!J && c->sampled_residuals) {
    /* one sampled shot gives the residual and the profile, kept for u */
    memset(&res, 0, sizeof res);
    c->prof_valid = 0;
    if (balloon_profile_of(balloon_solver_shooter(c->s), model, &shot, 2, &c->prof, keep_end, &res) != BALLOON_OK)
      return 1;
    memcpy(c->prof_u, u, sizeof(double) * c->at.n);
    c->prof_valid = 1;
  } else if (balloon_shoot(balloon_solver_shooter(c->s), &shot, mask, &res) != BALLOON_OK) {
    return 1;
  }
  double R[3], Jr[3][4];
  int eq[3];
  const int neq = balloon_residual_rows(model, &res, R, J ? Jr : NULL);
  balloon_residual_components(model, eq);
  for (int i = 0; i < neq; i++) F[i] = R[i];
  if (c->at.q >= 0) F[neq] = (c->fix == BALLOON_FIX_L0 ? shot.l0 : shot.pe) - c->fixed_value;
  if (!J) return 0;
  memset(J, 0, sizeof(double) * m * n);
  for (int i = 0; i < neq; i++) {
    J[i + m * c->at.pe] = Jr[i][BALLOON_U_PE];
    J[i + m * c->at.alpha] = Jr[i][BALLOON_U_ALPHA];
    if (c->at.beta >= 0) J[i + m * c->at.beta] = Jr[i][BALLOON_U_BETA];
    J[i + m * c->at.l0] = Jr[i][BALLOON_U_L0];
    if (c->at.q >= 0)   /* the eyelet radius only moves the target */
      J[i + m * c->at.q] = qs >= 0 ? res.dr[qs][eq[i]] : (eq[i] == 0 ? -1.0 : 0.0);
  }
  if (c->at.q >= 0) J[neq + m * (c->fix == BALLOON_FIX_L0 ? c->at.l0 : c->at.pe)] = 1.0;
  return 0;
}

/* Which continued parameters have exact second derivatives: none needs
 * nothing; the eyelet radius none are needed (it moves the target
 * linearly); h enters only the start; a fixed Λ enters through the law's
 * Λ-derivatives, γ through its p-derivatives (the law depends on p/γ),
 * b through the law's b-derivatives, d_n linearly through the drag: all
 * carried by the second-order shot.  (Λ = λ_e is no parameter.) */
static bool curve_has_fuu(balloon_param q, const balloon_model *m)
{
  return q == BALLOON_NONE || q == BALLOON_EYELET_RADIUS || q == BALLOON_H || q == BALLOON_GAMMA
      || q == BALLOON_B || (q == BALLOON_DN && !balloon_model_planar(m))
      || (q == BALLOON_LAMBDA && m->lambda_mode == BALLOON_LAMBDA_FIXED);
}

/* H[:, j] = F_uu[v, e_j] from a second-order shot along v's (p_e, α, β)
 * part (and q's, for h, γ, d_n, b or a fixed Λ): the p_j columns from z_j and, for
 * v's l0 part, d/ds ∂r/∂p_j; the l0 column from d/ds of the directional
 * sensitivity and r''; the row that holds l0 or p_e is linear: zero. */
static int curve_fuu(const double *u, const double *v, double *H, void *params)
{
  balloon_curve *c = params;
  if (c->at.q >= 0 && !curve_has_fuu(c->q, balloon_solver_model(c->s))) return 1;
  const int n = c->problem.n, m = n - 1;
  balloon_shot shot;
  balloon_curve_shot_at(c, u, &shot);
  balloon_shot_second q;
  memset(&q, 0, sizeof q);
  q.v[0] = v[c->at.pe];
  q.v[1] = v[c->at.alpha];
  q.v[2] = c->at.beta >= 0 ? v[c->at.beta] : 0.0;
  /* h, γ, d_n, b and a fixed Λ are differentiated by in the shot itself; the
   * eyelet radius only moves the target, linearly: no second derivatives */
  const int qs = sens_of_param(c->q);
  if (c->at.q >= 0 && qs >= 0) {
    q.q = (balloon_param)qs;
    q.v[3] = v[c->at.q];
  }
  balloon_shot_result res;
  if (balloon_shoot_second(balloon_solver_shooter(c->s), &shot, &q, &res) != BALLOON_OK) return 1;
  const double vl = v[c->at.l0];
  const bool planar = c->at.beta < 0;
  int eq[3];
  const int neq = balloon_residual_components(balloon_solver_model(c->s), eq);
  const int col[3] = {c->at.pe, c->at.alpha, c->at.beta};
  memset(H, 0, sizeof(double) * m * n);
  for (int i = 0; i < neq; i++) {
    for (int j = 0; j < (planar ? 2 : 3); j++) H[i + m * col[j]] = q.z[j][eq[i]] + vl * q.sdot[j][eq[i]];
    H[i + m * c->at.l0] = q.svdot[eq[i]] + vl * q.fdot[eq[i]];
    if (c->at.q >= 0 && qs >= 0) H[i + m * c->at.q] = q.z[3][eq[i]] + vl * q.sdot[3][eq[i]];
  }
  return 0;
}

int balloon_curve_profile(balloon_curve *c, const double *u, balloon_profile *out)
{
  const int n = c->at.n;   /* the profile depends on these alone */
  if (c->prof_valid && memcmp(u, c->prof_u, sizeof(double) * n) == 0) {
    *out = c->prof;
    return BALLOON_OK;
  }
  balloon_shot shot;
  balloon_curve_shot_at(c, u, &shot);
  int st = balloon_profile_of(balloon_solver_shooter(c->s), balloon_solver_model(c->s), &shot, 2,
                              &c->prof, NULL, NULL);
  c->prof_valid = st == BALLOON_OK;
  if (st != BALLOON_OK) return st;
  memcpy(c->prof_u, u, sizeof(double) * n);
  *out = c->prof;
  return BALLOON_OK;
}

/* Shot positions carry an integration error of about rtol times the
 * deformed length λ_e l0 of the string, which reaches hundreds at high
 * stretch (by the quadrature, rtol: balloon_solver_residual_scale). */
static double curve_residual_scale(const double *u, void *params)
{
  balloon_curve *c = params;
  return balloon_solver_residual_scale(c->s, u[c->at.pe], u[c->at.l0]);
}

static int curve_invariant(const double *u, void *params)
{
  balloon_profile pr;
  if (balloon_curve_profile(params, u, &pr) != BALLOON_OK) return -1;
  return pr.axis_crossings;
}

/* NULL, with the constructors' status and reason said */
void balloon_curve_set_held(balloon_curve *c, double value) { c->fixed_value = value; }

static void *refuse(int *status, const char **why, int st, const char *reason)
{
  if (status) *status = st;
  if (why) *why = reason;
  return NULL;
}

balloon_curve *balloon_curve_create(const balloon_solver *from, balloon_param q, balloon_fix fix,
                                    double fixed_value, int *status, const char **why)
{
  if (q != BALLOON_NONE && (q < BALLOON_GAMMA || q > BALLOON_EYELET_RADIUS))
    return refuse(status, why, BALLOON_EINVAL, "q: not a model parameter");
  if (fix != BALLOON_FIX_L0 && fix != BALLOON_FIX_PE)
    return refuse(status, why, BALLOON_EINVAL, "fix: neither l0 nor p_e");
  balloon_curve *c = calloc(1, sizeof *c);
  if (!c) return refuse(status, why, BALLOON_ENOMEM, "out of memory");
  c->s = balloon_solver_clone(from);
  if (!c->s) {
    free(c);
    return refuse(status, why, BALLOON_ENOMEM, "out of memory");
  }
  balloon_solver *s = c->s;
  balloon_model *model = balloon_solver_model(s);
  /* the kind is fixed here: continued in d_n, the drag system throughout
   * (at d_n = 0 too, where AUTO would be planar and the layout would lose β) */
  if (q == BALLOON_DN && model->kind == BALLOON_KIND_AUTO) model->kind = BALLOON_KIND_DRAG;
  if ((q == BALLOON_DN && model->kind == BALLOON_KIND_PLANAR)
      || (q == BALLOON_LAMBDA && model->lambda_mode != BALLOON_LAMBDA_FIXED)) {
    balloon_curve_free(c);
    return refuse(status, why, BALLOON_EINVAL,
                  q == BALLOON_DN ? "q: d_n is not free in the planar model" : "q: Lambda is not free when Lambda = lambda_e");
  }
  if (status) *status = BALLOON_OK;
  c->q = q;
  c->fix = fix;
  c->fixed_value = fixed_value;
  /* the launch unknowns as every solver lays them out, then q */
  int unknowns[4];
  int n = balloon_launch_unknowns(model, BALLOON_FIX_NONE, unknowns);
  int *slot[4] = {&c->at.pe, &c->at.alpha, &c->at.beta, &c->at.l0};
  c->at.beta = -1;
  for (int j = 0; j < n; j++) *slot[unknowns[j]] = j;
  c->at.q = q != BALLOON_NONE ? n++ : -1;
  c->at.held = q == BALLOON_NONE ? -1 : fix == BALLOON_FIX_L0 ? c->at.l0 : c->at.pe;
  c->names[c->at.pe] = "pe";
  c->names[c->at.alpha] = "alpha";
  if (c->at.beta >= 0) c->names[c->at.beta] = "beta";
  c->names[c->at.l0] = "l0";
  if (c->at.q >= 0) c->names[c->at.q] = balloon_param_name(q);
  c->at.n = n;
  c->problem.n = n;
  c->segments = 1;
  c->problem.names = c->names;
  c->problem.fdf = curve_fdf;
  /* planar: the axis crossings change only where the string lies on the
   * axis (x = x' = 0 makes x ≡ 0), i.e. at branch points.  With drag the
   * count (near-approaches to the axis) changes continuously along a
   * branch, and guarding it only made the tracer refuse good steps */
  c->problem.invariant = c->at.beta < 0 ? curve_invariant : NULL;
  c->problem.scale = NULL;
  c->problem.residual_scale = curve_residual_scale;
  /* second derivatives, for folds by Newton (variational sensitivities only) */
  c->problem.fuu = curve_has_fuu(q, balloon_solver_model(s))
                   && balloon_solver_method(s) != BALLOON_SENS_CVODES ? curve_fuu : NULL;
  c->problem.params = c;
  return c;
}

/* F and the sparse J of the segments' system */
static int curve_fdf_multiple(const double *u, double *F, double *J, void *params)
{
  balloon_curve *c = params;
  return balloon_multishoot_eval(c->ms, u, F, J) == BALLOON_OK ? 0 : 1;
}

balloon_curve *balloon_curve_create_multiple(const balloon_solver *s, int segments, int *status, const char **why)
{
  if (segments < 2 || segments > BALLOON_MULTISHOOT_MAX)
    return refuse(status, why, BALLOON_EINVAL, "segments: out of 2..256");
  balloon_curve *c = balloon_curve_create(s, BALLOON_NONE, BALLOON_FIX_L0, 0.0, status, why);
  if (!c) return NULL;
  c->ms = balloon_multishoot_create_curve(balloon_solver_shooter(c->s), balloon_solver_model(c->s), segments);
  if (!c->ms) {
    balloon_curve_free(c);
    return refuse(status, why, BALLOON_ENOMEM, "out of memory");
  }
  c->pattern = balloon_multishoot_pattern(c->ms);
  c->problem.n = balloon_multishoot_size(c->ms);
  c->problem.names = NULL;
  c->problem.fdf = curve_fdf_multiple;
  c->problem.fuu = NULL;          /* no second derivatives of segments: folds by Brent */
  c->problem.pattern = &c->pattern;
  c->segments = segments;
  return c;
}

int balloon_curve_segments(const balloon_curve *c) { return c->segments; }

void balloon_curve_free(balloon_curve *c)
{
  if (!c) return;
  balloon_multishoot_free(c->ms);
  balloon_solver_free(c->s);
  free(c);
}

balloon_solver *balloon_curve_solver(balloon_curve *c) { return c->s; }

int balloon_curve_set(balloon_curve *c, balloon_param q, double value)
{
  if (q == BALLOON_NONE || q == c->q) return BALLOON_EINVAL;
  double *slot = balloon_param_slot(balloon_solver_model(c->s), q);
  if (!slot) return BALLOON_EINVAL;
  const double old = *slot;
  *slot = value;
  if (balloon_model_check(balloon_solver_model(c->s), NULL) != BALLOON_OK) {
    *slot = old;
    return BALLOON_EINVAL;
  }
  c->prof_valid = 0;
  return BALLOON_OK;
}

cont_tracer_opts balloon_curve_tracer_opts(const balloon_curve *c, double rtol)
{
  cont_tracer_opts o = cont_tracer_defaults();
  o.ftol = rtol;
  o.accept = 100.0 * rtol;   /* the residual's noise floor: 10–20 rtol at rtol 1e-12 (as solve) */
  o.folds = cont_unknowns_none();
  const int watched[3] = {c->at.pe, c->at.l0, c->at.q};
  for (int f = 0; f < 3; f++)
    if (watched[f] >= 0 && watched[f] != c->at.held) cont_unknowns_add(&o.folds, watched[f]);
  return o;
}

void balloon_curve_sample_residuals(balloon_curve *c, int on) { c->sampled_residuals = on; }

const cont_problem *balloon_curve_problem(const balloon_curve *c) { return &c->problem; }

balloon_curve_layout balloon_curve_layout_of(const balloon_curve *c) { return c->at; }

const balloon_model *balloon_curve_model(const balloon_curve *c) { return balloon_solver_model(c->s); }
