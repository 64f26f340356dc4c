/* A minimal task pool (pthreads) for the stages' independent pieces of work (remesh patches, AABB
 * sub-traversals): tasks 0..n-1 are handed out in order by an atomic counter and each task writes only
 * its own results, so the outcome never depends on the thread count or the schedule.
 * This PETSc is built without PETSC_HAVE_THREADSAFETY: a task may use PetscMalloc/PetscFree and
 * PetscCall, but must create no PETSc object and print nothing; LmTasksThreads() returns 1 when PETSc
 * keeps global state per call (-malloc_debug, -log_view, -info). */
#ifndef LUMEN_TASKS_H
#define LUMEN_TASKS_H

#include "lmmesh.h"

typedef PetscErrorCode (*LmTaskFn)(void *ctx, LmInt task, LmInt thread);

/* LmTasksRun - run fn(ctx, k, thread) for k in [0, ntask) on up to nthreads threads (the caller is
   thread 0; thread < min(nthreads, ntask, 16)).  Returns the error of the first failing task in task
   order.  Not collective. */
PETSC_EXTERN PetscErrorCode LmTasksRun(LmInt nthreads, LmInt ntask, LmTaskFn fn, void *ctx);
/* LmTasksDefaultThreads - the number of online cores, at most 4 (the default of the -*_threads options). */
PETSC_EXTERN LmInt LmTasksDefaultThreads(void);
/* LmTasksThreads - the thread count to use for a requested one: 1 when PETSc's malloc debugging, logging
   or -info is on (their global state is not thread-safe in this PETSc build), else `requested`. */
PETSC_EXTERN PetscErrorCode LmTasksThreads(LmInt requested, LmInt *used);

#endif
