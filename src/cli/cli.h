/* lumen command-line layer: each command is a function in its own file (cmd_<name>.c) that parses
 * options from PETSc's options database, calls the stage libraries and writes files. */
#ifndef LUMEN_CLI_H
#define LUMEN_CLI_H

#include "lmmesh.h"

typedef PetscErrorCode (*LmCommandFn)(int argc, char **argv);
typedef struct {
  const char *name;
  LmCommandFn fn;
  const char *summary; /* one line for `lumen -h` */
  const char *usage;   /* full text for `lumen <command> -h` */
} LmCommand;

/* LmCliPositional - the k-th (0-based) positional argument after the command name (an argument that
   is neither an option "-name" nor the value following one), or NULL. */
const char *LmCliPositional(int argc, char **argv, int k);
/* LmCliRequireInput - *path = first positional argument; error with usage hint if missing or unreadable. */
PetscErrorCode LmCliRequireInput(int argc, char **argv, const char *cmd, const char **path);
/* LmCliRequireOutput - the value of -o into out (error if missing). */
PetscErrorCode LmCliRequireOutput(const char *cmd, char *out, size_t len);
/* LmCliWantsHelp - true when -help is given: a command then parses its options inside
   PetscOptionsBegin/End (so PETSc lists each with its default) and returns without doing work.
   (-h prints the usage text in main() and never reaches the command.) */
PetscBool LmCliWantsHelp(void);

/* The command table (commands.c). */
extern const LmCommand LmCommands[];

#endif
