/* fastvec.h — serial N_Vectors whose arithmetic is compiled with the
 * toolkit (why: continuation/fastvec.c); used by the shots and by Newton. */
#ifndef CONT_FASTVEC_H
#define CONT_FASTVEC_H

#include <sundials/sundials_context.h>
#include <sundials/sundials_nvector.h>

#ifdef __cplusplus
extern "C" {
#endif

/* A serial vector of length n (N_VGetArrayPointer, N_VClone, N_VDestroy as
 * usual; its clones share the faster operations). */
N_Vector cont_fastvec_new(long n, SUNContext ctx);

#ifdef __cplusplus
}
#endif

#endif
