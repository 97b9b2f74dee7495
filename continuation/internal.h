/* internal.h — what libcont's own files share and its users do not see. */
#ifndef CONT_INTERNAL_H
#define CONT_INTERNAL_H

#include "cont/newton.h"
#include "cont/tracer.h"

/* The tracer's Newton handle for the fold's minimally augmented system
 * (n × n, dense), made on first use and kept: one SUNContext per tracer,
 * not one per fold located.  NULL without memory. */
cont_newton *cont_tracer_fold_newton(cont_tracer *tr);

#endif
