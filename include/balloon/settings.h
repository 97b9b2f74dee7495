/* settings.h — the model and the accuracy by name: the options every face
 * of balloon shares (the command line's --gamma … --clock, a scene's
 * [model] and [accuracy] keys, the Python module's keywords), with one set
 * of rules and one set of messages.
 *
 * A setting is named as the command line's long option without its
 * dashes ("gamma", "h", "dn", "b", "Lambda", "eyelet-radius", "model";
 * "accuracy", "rtol", "atol", "method", "integrator", "clock",
 * "quadrature-nodes") and given as text, as a user types it.  A value
 * out of its domain is refused with a message that names the option as
 * the command line spells it ("--rtol: must lie in [1e-14, 1e-2], got
 * '1'"), so every face reports the same rule in the same words. */
#ifndef BALLOON_SETTINGS_H
#define BALLOON_SETTINGS_H

#include <stddef.h>

#include "balloon/model.h"
#include "balloon/solve.h"

#ifdef __cplusplus
extern "C" {
#endif

typedef struct {
  balloon_model model;
  double rtol, atol;          /* [1e-8; rtol/100] */
  int has_rtol, has_atol;     /* given explicitly (a preset sets only what was not) */
  double preset_rtol;         /* from "accuracy" (0: none) */
  balloon_sens_method method; /* [auto] */
  balloon_integrator integrator;   /* [adams] */
  balloon_clock clock;        /* [tension] */
  int quadrature_nodes;       /* [0: adaptive] */
} balloon_settings;

/* The command line's defaults: balloon_model_default, rtol 1e-8, method
 * auto, Adams in the tension clock. */
void balloon_settings_init(balloon_settings *c);

/* Set one by name.  BALLOON_OK; BALLOON_EINVAL with why (the message,
 * naming --NAME) for a value out of its domain; BALLOON_ENOTFOUND when
 * name is not a setting (why untouched). */
int balloon_settings_set(balloon_settings *c, const char *name, const char *value, char *why, size_t whylen);

/* After the last set: the model checked as a whole, the quadrature only
 * without drag, a preset's rtol where none was given, atol rtol/100 where
 * none was.  BALLOON_OK or BALLOON_EINVAL with why. */
int balloon_settings_finish(balloon_settings *c, char *why, size_t whylen);

/* A solver for finished settings (model, method, integrator, clock,
 * quadrature nodes, tolerances); NULL when out of memory. */
balloon_solver *balloon_settings_solver(const balloon_settings *c);

/* The settings' names, NULL-terminated: the model's, then the accuracy's. */
extern const char *const balloon_model_setting_names[];
extern const char *const balloon_accuracy_setting_names[];

/* Text as numbers and names, with the messages every face prints (opt is
 * the option as the user knows it, e.g. "--rtol"): BALLOON_OK, or
 * BALLOON_EINVAL with why.  A number is finite and whole text; a whole
 * number lies in lo..hi; a choice is one of choices (NULL-terminated),
 * its index into *index, and a near miss named ("did you mean …?"). */
int balloon_text_number(const char *opt, const char *text, double *out, char *why, size_t whylen);
int balloon_text_integer(const char *opt, const char *text, long lo, long hi, long *out, char *why, size_t whylen);
int balloon_text_choice(const char *opt, const char *text, const char *const *choices, int *index, char *why,
                        size_t whylen);

/* The word of words nearest word (a prefix of 3 or more letters, or 2
 * edits at most), or NULL. */
const char *balloon_text_suggest(const char *word, const char *const *words);

#ifdef __cplusplus
}
#endif

#endif
