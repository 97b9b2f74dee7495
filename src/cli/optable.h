/* optable.h — the command line's options as tables: one table per
 * command (and the shared ones: the model and accuracy, the balloon
 * named, the scene), parsed by one loop and printed as the usage, as
 * git's parse-options does.  An entry names a field of the command's
 * request (offsetof) and how its value is checked; a value out of range
 * gets one line naming the option, and an unknown option the nearest
 * known one. */
#ifndef BALLOON_CLI_OPTABLE_H
#define BALLOON_CLI_OPTABLE_H

#include <stddef.h>
#include <stdio.h>

typedef enum {
  CLI_OPT_END,        /* ends a table */
  CLI_OPT_HEADING,    /* usage only: help is a heading ("accuracy:") */
  CLI_OPT_FLAG,       /* no value: the int field is set to 1 */
  CLI_OPT_NUMBER,     /* a finite double in [lo, hi] */
  CLI_OPT_POSITIVE,   /* a double > 0 (and ≤ hi when hi > 0) */
  CLI_OPT_DELTA0,     /* a double < 1 (a Δ0) */
  CLI_OPT_INT,        /* an int in [lo, hi] */
  CLI_OPT_LONG,       /* a long in [lo, hi] */
  CLI_OPT_STRING,     /* a const char * (the argument itself) */
  CLI_OPT_CHOICE,     /* one of choices: the int field set to values[k] */
  CLI_OPT_CALL,       /* call(cmd, name, value, request): 1 done, −1 refused (said) */
  CLI_OPT_IGNORE      /* taken out before parsing (--scene, --curve): known, skipped */
} cli_opt_kind;

/* No "given" flag for an entry. */
#define CLI_NO_FLAG ((size_t)-1)

typedef struct {
  cli_opt_kind kind;
  const char *name;            /* the long name without "--" */
  size_t field;                /* offsetof the value in the request */
  size_t given;                /* offsetof an int set to 1 when the option is given, or CLI_NO_FLAG */
  double lo, hi;               /* NUMBER, INT: the range (both ends in); POSITIVE: hi > 0 an upper bound */
  const char *const *choices;  /* CHOICE: NULL-terminated names ... */
  const int *values;           /* ... and their values */
  int (*call)(const char *cmd, const char *name, const char *value, void *request);
  const char *arg;             /* the value's name in the usage ("X", "FILE"); NULL for a flag */
  const char *help;            /* the usage's text; lines after the first are indented to it */
} cli_opt;

/* Table entries.  F: the request's type; field its member. */
#define CLI_HEADING(text) {CLI_OPT_HEADING, NULL, 0, CLI_NO_FLAG, 0, 0, NULL, NULL, NULL, NULL, (text)}
#define CLI_FLAG(name, F, field, help)                                                          \
  {CLI_OPT_FLAG, (name), offsetof(F, field), CLI_NO_FLAG, 0, 0, NULL, NULL, NULL, NULL, (help)}
#define CLI_NUMBER(name, F, field, given, lo, hi, arg, help)                                    \
  {CLI_OPT_NUMBER, (name), offsetof(F, field), (given), (lo), (hi), NULL, NULL, NULL, (arg), (help)}
#define CLI_POSITIVE(name, F, field, given, arg, help)                                          \
  {CLI_OPT_POSITIVE, (name), offsetof(F, field), (given), 0, 0, NULL, NULL, NULL, (arg), (help)}
#define CLI_DELTA0(name, F, field, given, arg, help)                                            \
  {CLI_OPT_DELTA0, (name), offsetof(F, field), (given), 0, 0, NULL, NULL, NULL, (arg), (help)}
#define CLI_INT(name, F, field, given, lo, hi, arg, help)                                       \
  {CLI_OPT_INT, (name), offsetof(F, field), (given), (lo), (hi), NULL, NULL, NULL, (arg), (help)}
#define CLI_LONG(name, F, field, given, lo, hi, arg, help)                                      \
  {CLI_OPT_LONG, (name), offsetof(F, field), (given), (lo), (hi), NULL, NULL, NULL, (arg), (help)}
#define CLI_STRING(name, F, field, arg, help)                                                   \
  {CLI_OPT_STRING, (name), offsetof(F, field), CLI_NO_FLAG, 0, 0, NULL, NULL, NULL, (arg), (help)}
#define CLI_CHOICE(name, F, field, choices, values, arg, help)                                  \
  {CLI_OPT_CHOICE, (name), offsetof(F, field), CLI_NO_FLAG, 0, 0, (choices), (values), NULL, (arg), (help)}
#define CLI_CALL(name, fn, arg, help)                                                           \
  {CLI_OPT_CALL, (name), 0, CLI_NO_FLAG, 0, 0, NULL, NULL, (fn), (arg), (help)}
#define CLI_IGNORE(name) {CLI_OPT_IGNORE, (name), 0, CLI_NO_FLAG, 0, 0, NULL, NULL, NULL, NULL, NULL}
#define CLI_END {CLI_OPT_END, NULL, 0, CLI_NO_FLAG, 0, 0, NULL, NULL, NULL, NULL, NULL}
#define CLI_GIVEN(F, field) offsetof(F, field)

/* One table of a command's options, with the part of the request it
 * writes: request + offset is what the table's offsets count from (a
 * shared table writes a member struct of the request). */
typedef struct {
  const cli_opt *opts;
  size_t offset;
} cli_table;

/* Parse argv (argv[0] the command) by the NULL-terminated tables into
 * request, each entry's field at request + its table's offset + its
 * field.  -h or --help: the usage on stdout (head first, then every
 * table), 1.  0: parsed, no operands left; −1: a bad option, value or
 * operand, said on stderr naming it. */
int cli_parse(const char *cmd, int argc, char **argv, const cli_table *tables, void *request, const char *head);

/* The same for a command with operands (batch's scene files): they are
 * left at argv[*operands ..] (in order, after the options). */
int cli_parse_operands(const char *cmd, int argc, char **argv, const cli_table *tables, void *request,
                       const char *head, int *operands);

/* The usage: head, then each table's entries, options padded to one
 * column. */
void cli_usage(FILE *fp, const char *head, const cli_table *tables);

/* Whether the option of that long name takes a value (0 for a flag, or
 * for a name no table knows). */
int cli_tables_value(const cli_table *tables, const char *name);

#endif
