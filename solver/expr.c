/* A small arithmetic expression language for user-given fields (-ns_inlet_profile): recursive-descent parsing
 * (one function per precedence level) into a flat node array, evaluated recursively.
 *   expr    := term (('+' | '-') term)*
 *   term    := unary (('*' | '/') unary)*
 *   unary   := ('-' | '+') unary | power
 *   power   := primary ('^' unary)?          (right-associative; -x^2 = -(x^2), 2^-1 = 0.5)
 *   primary := number | variable | constant | function '(' expr ')' | '(' expr ')'
 * Numbers: C syntax (1, 0.5, 2e-3).  Functions: sqrt exp log sin cos tan abs.  Constant: pi.  Variables: the
 * names given to LmExprParse.  Errors name the option, the position (1-based column) and what was expected. */
#include "lmsolver.h"
#include <ctype.h>
#include <math.h>
#include <stdlib.h>
#include <string.h>

enum { N_NUM, N_VAR, N_ADD, N_SUB, N_MUL, N_DIV, N_POW, N_NEG, N_FUN };
enum { F_SQRT, F_EXP, F_LOG, F_SIN, F_COS, F_TAN, F_ABS, F_N };
static const char *fnames[F_N] = {"sqrt", "exp", "log", "sin", "cos", "tan", "abs"};

typedef struct {
  int    op, a, b; /* children (node indices) */
  double v;        /* number, or variable / function index */
} Node;

struct _p_LmExpr {
  Node *n;
  int   nn, cap, root;
};

typedef struct {
  const char  *s, *what;
  size_t       pos;
  int          nvar;
  const char *const *vars;
  struct _p_LmExpr *e;
} Parser;

static PetscErrorCode add(Parser *P, int op, int a, int b, double v, int *id)
{
  PetscFunctionBegin;
  if (P->e->nn == P->e->cap) {
    Node *nn;
    P->e->cap = P->e->cap ? 2 * P->e->cap : 32;
    PetscCall(PetscMalloc1(P->e->cap, &nn));
    if (P->e->nn) PetscCall(PetscArraycpy(nn, P->e->n, P->e->nn));
    PetscCall(PetscFree(P->e->n));
    P->e->n = nn;
  }
  P->e->n[P->e->nn] = (Node){op, a, b, v};
  *id               = P->e->nn++;
  PetscFunctionReturn(0);
}

static void skip(Parser *P)
{
  while (P->s[P->pos] && isspace((unsigned char)P->s[P->pos])) P->pos++;
}

static PetscErrorCode parse_expr(Parser *P, int *id);
static PetscErrorCode parse_unary(Parser *P, int *id);

#define PERR(P, ...) SETERRQ(PETSC_COMM_SELF, PETSC_ERR_ARG_WRONG, __VA_ARGS__)

static PetscErrorCode parse_primary(Parser *P, int *id)
{
  const char *s = P->s;

  PetscFunctionBegin;
  skip(P);
  if (s[P->pos] == '(') {
    size_t open = P->pos;
    P->pos++;
    PetscCall(parse_expr(P, id));
    skip(P);
    if (s[P->pos] != ')') PERR(P, "%s \"%s\": column %d: expected ')' to close the '(' at column %d", P->what, s, (int)P->pos + 1, (int)open + 1);
    P->pos++;
    PetscFunctionReturn(0);
  }
  if (isdigit((unsigned char)s[P->pos]) || (s[P->pos] == '.' && isdigit((unsigned char)s[P->pos + 1]))) {
    char  *end;
    double v = strtod(s + P->pos, &end);
    P->pos   = (size_t)(end - s);
    PetscCall(add(P, N_NUM, -1, -1, v, id));
    PetscFunctionReturn(0);
  }
  if (isalpha((unsigned char)s[P->pos]) || s[P->pos] == '_') {
    size_t st = P->pos, len;
    char   name[32];
    while (isalnum((unsigned char)s[P->pos]) || s[P->pos] == '_') P->pos++;
    len = P->pos - st;
    if (len >= sizeof(name)) PERR(P, "%s \"%s\": column %d: name too long", P->what, s, (int)st + 1);
    memcpy(name, s + st, len);
    name[len] = 0;
    for (int v = 0; v < P->nvar; v++)
      if (!strcmp(name, P->vars[v])) {
        PetscCall(add(P, N_VAR, -1, -1, v, id));
        PetscFunctionReturn(0);
      }
    if (!strcmp(name, "pi")) {
      PetscCall(add(P, N_NUM, -1, -1, PETSC_PI, id));
      PetscFunctionReturn(0);
    }
    for (int f = 0; f < F_N; f++)
      if (!strcmp(name, fnames[f])) {
        int arg;
        skip(P);
        if (s[P->pos] != '(') PERR(P, "%s \"%s\": column %d: expected '(' after the function %s", P->what, s, (int)P->pos + 1, name);
        P->pos++;
        PetscCall(parse_expr(P, &arg));
        skip(P);
        if (s[P->pos] != ')') PERR(P, "%s \"%s\": column %d: expected ')' to close %s(", P->what, s, (int)P->pos + 1, name);
        P->pos++;
        PetscCall(add(P, N_FUN, arg, -1, f, id));
        PetscFunctionReturn(0);
      }
    {
      char known[256] = "";
      for (int v = 0; v < P->nvar; v++) {
        PetscCall(PetscStrlcat(known, P->vars[v], sizeof(known)));
        PetscCall(PetscStrlcat(known, " ", sizeof(known)));
      }
      PERR(P, "%s \"%s\": column %d: unknown name '%s' (variables: %sconstant: pi; functions: sqrt exp log sin cos tan abs)", P->what, s, (int)st + 1, name, known);
    }
  }
  if (!s[P->pos]) PERR(P, "%s \"%s\": column %d: unexpected end of the expression, expected a number, a name or '('", P->what, s, (int)P->pos + 1);
  PERR(P, "%s \"%s\": column %d: unexpected '%c', expected a number, a name or '('", P->what, s, (int)P->pos + 1, s[P->pos]);
}

static PetscErrorCode parse_power(Parser *P, int *id)
{
  int a, b;

  PetscFunctionBegin;
  PetscCall(parse_primary(P, &a));
  skip(P);
  if (P->s[P->pos] == '^') {
    P->pos++;
    PetscCall(parse_unary(P, &b));
    PetscCall(add(P, N_POW, a, b, 0, id));
  } else *id = a;
  PetscFunctionReturn(0);
}

static PetscErrorCode parse_unary(Parser *P, int *id)
{
  PetscFunctionBegin;
  skip(P);
  if (P->s[P->pos] == '-') {
    int a;
    P->pos++;
    PetscCall(parse_unary(P, &a));
    PetscCall(add(P, N_NEG, a, -1, 0, id));
  } else if (P->s[P->pos] == '+') {
    P->pos++;
    PetscCall(parse_unary(P, id));
  } else PetscCall(parse_power(P, id));
  PetscFunctionReturn(0);
}

static PetscErrorCode parse_term(Parser *P, int *id)
{
  int a, b;

  PetscFunctionBegin;
  PetscCall(parse_unary(P, &a));
  for (;;) {
    char c;
    skip(P);
    c = P->s[P->pos];
    if (c != '*' && c != '/') break;
    P->pos++;
    PetscCall(parse_unary(P, &b));
    PetscCall(add(P, c == '*' ? N_MUL : N_DIV, a, b, 0, &a));
  }
  *id = a;
  PetscFunctionReturn(0);
}

static PetscErrorCode parse_expr(Parser *P, int *id)
{
  int a, b;

  PetscFunctionBegin;
  PetscCall(parse_term(P, &a));
  for (;;) {
    char c;
    skip(P);
    c = P->s[P->pos];
    if (c != '+' && c != '-') break;
    P->pos++;
    PetscCall(parse_term(P, &b));
    PetscCall(add(P, c == '+' ? N_ADD : N_SUB, a, b, 0, &a));
  }
  *id = a;
  PetscFunctionReturn(0);
}

PetscErrorCode LmExprParse(const char *src, const char *what, int nvar, const char *const *vars, LmExpr *expr)
{
  Parser P;
  LmExpr e;

  PetscFunctionBegin;
  *expr = NULL;
  PetscCheck(src, PETSC_COMM_SELF, PETSC_ERR_ARG_NULL, "%s: no expression", what);
  PetscCall(PetscNew(&e));
  P.s    = src;
  P.what = what;
  P.pos  = 0;
  P.nvar = nvar;
  P.vars = vars;
  P.e    = e;
  {
    PetscErrorCode ierr = parse_expr(&P, &e->root);
    if (!ierr) {
      skip(&P);
      if (src[P.pos]) {
        LmExprDestroy(&e);
        SETERRQ(PETSC_COMM_SELF, PETSC_ERR_ARG_WRONG, "%s \"%s\": column %d: unexpected '%c' after a complete expression (missing operator?)", what, src, (int)P.pos + 1, src[P.pos]);
      }
    } else {
      LmExprDestroy(&e);
      PetscCall(ierr);
    }
  }
  *expr = e;
  PetscFunctionReturn(0);
}

static double eval(const Node *n, int i, const double *x)
{
  const Node *d = &n[i];
  switch (d->op) {
  case N_NUM: return d->v;
  case N_VAR: return x[(int)d->v];
  case N_ADD: return eval(n, d->a, x) + eval(n, d->b, x);
  case N_SUB: return eval(n, d->a, x) - eval(n, d->b, x);
  case N_MUL: return eval(n, d->a, x) * eval(n, d->b, x);
  case N_DIV: return eval(n, d->a, x) / eval(n, d->b, x);
  case N_POW: return pow(eval(n, d->a, x), eval(n, d->b, x));
  case N_NEG: return -eval(n, d->a, x);
  default: {
    const double a = eval(n, d->a, x);
    switch ((int)d->v) {
    case F_SQRT: return sqrt(a);
    case F_EXP: return exp(a);
    case F_LOG: return log(a);
    case F_SIN: return sin(a);
    case F_COS: return cos(a);
    case F_TAN: return tan(a);
    default: return fabs(a);
    }
  }
  }
}

double LmExprEval(LmExpr e, const double *vars)
{
  return eval(e->n, e->root, vars);
}

PetscErrorCode LmExprDestroy(LmExpr *e)
{
  PetscFunctionBegin;
  if (!*e) PetscFunctionReturn(0);
  PetscCall(PetscFree((*e)->n));
  PetscCall(PetscFree(*e));
  PetscFunctionReturn(0);
}
