/* The task pool of lmtasks.h: pthreads with an atomic task counter (C11 <stdatomic.h>). */
#include "lmtasks.h"
#include <pthread.h>
#include <stdatomic.h>
#include <unistd.h>

typedef struct {
  LmTaskFn        fn;
  void           *ctx;
  LmInt           ntask;
  atomic_int      next, failed;
  PetscErrorCode *err;
} TaskPool;
typedef struct {
  TaskPool *pool;
  LmInt     thread;
} TaskArg;

static void *task_worker(void *arg)
{
  TaskArg  *a = (TaskArg *)arg;
  TaskPool *P = a->pool;
  for (;;) {
    int k = atomic_fetch_add(&P->next, 1);
    if (k >= P->ntask || atomic_load(&P->failed)) break;
    P->err[k] = P->fn(P->ctx, (LmInt)k, a->thread);
    if (P->err[k]) atomic_store(&P->failed, 1);
  }
  return NULL;
}

PetscErrorCode LmTasksRun(LmInt nthreads, LmInt ntask, LmTaskFn fn, void *ctx)
{
  TaskPool  P;
  TaskArg   args[16];
  pthread_t th[16];
  LmInt     nt = PetscMin(PetscMin(nthreads, ntask), 16), started = 1;

  PetscFunctionBegin;
  if (ntask <= 0) PetscFunctionReturn(0);
  if (nt <= 1) {
    for (LmInt k = 0; k < ntask; k++) PetscCall(fn(ctx, k, 0));
    PetscFunctionReturn(0);
  }
  P.fn    = fn;
  P.ctx   = ctx;
  P.ntask = ntask;
  atomic_init(&P.next, 0);
  atomic_init(&P.failed, 0);
  PetscCall(PetscCalloc1(ntask, &P.err));
  for (LmInt t = 0; t < nt; t++) args[t].pool = &P, args[t].thread = t;
  for (LmInt t = 1; t < nt; t++) {
    if (pthread_create(&th[t], NULL, task_worker, &args[t])) break; /* fewer threads: still correct */
    started++;
  }
  (void)task_worker(&args[0]);
  for (LmInt t = 1; t < started; t++) pthread_join(th[t], NULL);
  PetscErrorCode e = 0;
  for (LmInt k = 0; k < ntask && !e; k++) e = P.err[k];
  PetscCall(PetscFree(P.err));
  PetscCall(e);
  PetscFunctionReturn(0);
}

LmInt LmTasksDefaultThreads(void)
{
  long nc = sysconf(_SC_NPROCESSORS_ONLN);
  return (LmInt)PetscMax(1, PetscMin(nc, 4));
}

PetscErrorCode LmTasksThreads(LmInt requested, LmInt *used)
{
  PetscBool         info, cset, excl, locked, logging, mdebug, mdump, minit;
  PetscInfoCommFlag cf;

  PetscFunctionBegin;
  PetscCall(PetscInfoGetInfo(&info, &cset, &excl, &locked, &cf));
  PetscCall(PetscLogIsActive(&logging));
  PetscCall(PetscMallocGetDebug(&mdebug, &minit, &mdump));
  *used = PetscMax(1, requested);
  if (info || logging || mdebug || mdump) *used = 1;
  PetscFunctionReturn(0);
}
