/* lumen - from segmented vessel surfaces to simulation-grade meshes, flow and WSS.
 *   lumen <command> IN -o OUT [-stage_option value ...]
 * Options go through PETSc's options database (-options_file F works, PETSc's own options pass through). */
#include "cli.h"
#include <stdlib.h>
#include <string.h>

static const char banner[] = "lumen: meshes and flow for segmented vessels\n";

/* Print only the first (initial) error message, plainly: "lumen: error: <message>". */
static PetscErrorCode lumen_error_handler(MPI_Comm comm, int line, const char *func, const char *file, PetscErrorCode n, PetscErrorType p, const char *mess, void *ctx)
{
  if (p == PETSC_ERROR_INITIAL) {
    fprintf(stderr, "lumen: error: %s\n", mess && mess[0] ? mess : "(no message)");
    if (getenv("LUMEN_TRACEBACK")) fprintf(stderr, "  at %s() %s:%d\n", func, file, line);
  } else if (getenv("LUMEN_TRACEBACK")) fprintf(stderr, "  from %s() %s:%d\n", func, file, line);
  return n;
}

static void usage(FILE *f)
{
  fprintf(f, "%susage: lumen <command> [IN] [-o OUT] [-option value ...]\n\ncommands:\n", banner);
  for (const LmCommand *c = LmCommands; c->name; c++) fprintf(f, "  %-10s %s\n", c->name, c->summary);
  fprintf(f, "\n`lumen <command> -h` describes a command and its options; PETSc options (-options_file F,\n-log_view, -ksp_monitor, ...) are accepted everywhere.\n");
}

int main(int argc, char **argv)
{
  const LmCommand *cmd = NULL;
  PetscErrorCode   ierr;

  if (argc < 2 || !strcmp(argv[1], "-h") || !strcmp(argv[1], "-help") || !strcmp(argv[1], "--help")) {
    usage(stdout);
    return argc < 2 ? 1 : 0;
  }
  for (const LmCommand *c = LmCommands; c->name; c++)
    if (!strcmp(c->name, argv[1])) cmd = c;
  if (!cmd) {
    fprintf(stderr, "lumen: error: unknown command '%s'\n", argv[1]);
    usage(stderr);
    return 2;
  }
  /* -h / --help: the command's usage, without starting PETSc (which would print its own help). */
  for (int i = 2; i < argc; i++)
    if (!strcmp(argv[i], "-h") || !strcmp(argv[i], "--help")) {
      printf("%s", cmd->usage);
      return 0;
    }
  /* Not started by a launcher (mpiexec/srun): a one-rank run needs no network transport.  Open MPI's
     singleton start-up otherwise spawns a daemon and probes UCX (~0.4-0.8 s wall of a 1 s remesh);
     the user's own OMPI_MCA_* settings win (overwrite 0). */
  if (!getenv("OMPI_COMM_WORLD_SIZE") && !getenv("PMIX_RANK") && !getenv("PMI_RANK") && !getenv("PMI_SIZE")) {
    setenv("OMPI_MCA_ess_singleton_isolated", "1", 0);
    setenv("OMPI_MCA_pml", "ob1", 0);
    setenv("OMPI_MCA_btl", "self", 0);
  }
  ierr = PetscInitialize(&argc, &argv, NULL, NULL);
  if (ierr) return (int)ierr;
  ierr = PetscPushErrorHandler(lumen_error_handler, NULL);
  /* -help: usage, then the command parses its options (PETSc lists each one) and returns. */
  if (!ierr && LmCliWantsHelp()) printf("%s", cmd->usage);
  if (!ierr) ierr = cmd->fn(argc, argv);
  if (ierr) {
    PetscFinalize();
    return 1;
  }
  ierr = PetscFinalize();
  return ierr ? 1 : 0;
}
