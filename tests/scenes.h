/* scenes.h — the model scenes the derivative tests run over: planar and drag,
 * virgin and softened, Λ fixed (also crossed inside the string) and Λ = λ_e,
 * each with a shot (not a solution) to differentiate at. */
#ifndef BALLOON_TEST_SCENES_H
#define BALLOON_TEST_SCENES_H

#include "balloon/model.h"
#include "balloon/shoot.h"

typedef struct {
  const char *name;
  double gamma, h, dn, b, Lambda;    /* Lambda ≤ 0: eyelet */
  balloon_kind kind;
  balloon_shot shot;
} scene;

static const scene scenes[] = {
  {"planar virgin", 33, 10, 0, 0, 0, BALLOON_KIND_AUTO, {15.0, 0.9, 0, 8.35}},
  {"planar softened, Lambda = eyelet", 33, 10, 0, 0.527, 0, BALLOON_KIND_AUTO, {7.0, -1.11, 0, 13.03}},
  {"planar softened, Lambda = 1.3 crossed", 33, 10, 0, 0.75, 1.3, BALLOON_KIND_AUTO, {7.0, -1.11, 0, 13.03}},
  {"drag, d_n = 0", 33, 10, 0, 0.527, 0, BALLOON_KIND_DRAG, {15.0, 0.9, 0.1, 8.35}},
  {"drag softened, Lambda = 2", 33, 10, 1, 0.527, 2.0, BALLOON_KIND_AUTO, {15.0, 0.9, 0.3, 8.35}},
  {"drag softened, Lambda = eyelet", 50, 10, 1, 0.75, 0, BALLOON_KIND_AUTO, {12.0, -1.0, -0.4, 12.0}},
  {"drag softened, Lambda = 1.25 crossed", 33, 10, 2, 0.527, 1.25, BALLOON_KIND_AUTO, {7.0, -1.11, 0.5, 13.03}},
};
enum { NSCENES = sizeof scenes / sizeof scenes[0] };

static inline void model_of(const scene *sc, balloon_model *m)
{
  balloon_model_default(m);
  m->gamma = sc->gamma;
  m->h = sc->h;
  m->dn = sc->dn;
  m->b = sc->b;
  m->kind = sc->kind;
  if (sc->Lambda > 0) {
    m->lambda_mode = BALLOON_LAMBDA_FIXED;
    m->Lambda = sc->Lambda;
  }
}

/* The scene's model into *m, its shot (β = 0 when planar) into *shot, and a
 * shooter on *m at rtol 1e-12 (*m must outlive it). */
static inline balloon_shooter *scene_shooter(const scene *sc, balloon_sens_method method, balloon_model *m,
                                             balloon_shot *shot)
{
  model_of(sc, m);
  balloon_shooter *sh = balloon_shooter_create(m, method);
  balloon_shooter_set_tolerances(sh, 1e-12, 1e-14);
  *shot = sc->shot;
  if (balloon_model_planar(m)) shot->beta = 0.0;
  return sh;
}

#endif
