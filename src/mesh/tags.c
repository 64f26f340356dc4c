/* Tag tables: integer face/region tags and their names. */
#include "lmmesh.h"
#include <string.h>

PetscErrorCode LmTagTableClear(LmTagTable *t)
{
  PetscFunctionBegin;
  PetscCall(PetscFree(t->id));
  PetscCall(PetscFree(t->name));
  t->n = t->cap = 0;
  PetscFunctionReturn(0);
}

PetscErrorCode LmTagTableCopy(const LmTagTable *src, LmTagTable *dst)
{
  PetscFunctionBegin;
  PetscCall(LmTagTableClear(dst));
  for (LmInt i = 0; i < src->n; i++) PetscCall(LmTagTableSet(dst, src->id[i], src->name[i]));
  PetscFunctionReturn(0);
}

/* LmTagTableSet - give tag id the name (replacing a previous one).  Input: id > 0, name non-empty,
   shorter than LM_TAG_NAME_LEN.  Not collective. */
PetscErrorCode LmTagTableSet(LmTagTable *t, LmInt id, const char *name)
{
  PetscFunctionBegin;
  PetscCheck(id > 0, PETSC_COMM_SELF, PETSC_ERR_ARG_OUTOFRANGE, "tag number %d must be positive", (int)id);
  PetscCheck(name && name[0] && strlen(name) < LM_TAG_NAME_LEN, PETSC_COMM_SELF, PETSC_ERR_ARG_WRONG, "tag name must have 1 to %d characters", LM_TAG_NAME_LEN - 1);
  for (LmInt i = 0; i < t->n; i++)
    if (t->id[i] == id) {
      PetscCall(PetscStrncpy(t->name[i], name, LM_TAG_NAME_LEN));
      PetscFunctionReturn(0);
    }
  if (t->n == t->cap) {
    LmInt  ncap = t->cap ? 2 * t->cap : 8;
    LmInt *nid;
    char (*nname)[LM_TAG_NAME_LEN];
    PetscCall(PetscMalloc1(ncap, &nid));
    PetscCall(PetscMalloc1(ncap, &nname));
    if (t->n) {
      PetscCall(PetscArraycpy(nid, t->id, t->n));
      PetscCall(PetscArraycpy(nname, t->name, t->n));
    }
    PetscCall(PetscFree(t->id));
    PetscCall(PetscFree(t->name));
    t->id = nid;
    t->name = nname;
    t->cap = ncap;
  }
  t->id[t->n] = id;
  PetscCall(PetscStrncpy(t->name[t->n], name, LM_TAG_NAME_LEN));
  t->n++;
  PetscFunctionReturn(0);
}

/* LmTagTableName - name of tag id, or NULL when it has none. */
const char *LmTagTableName(const LmTagTable *t, LmInt id)
{
  for (LmInt i = 0; i < t->n; i++)
    if (t->id[i] == id) return t->name[i];
  return NULL;
}

/* LmTagTableFind - tag number with that name, or -1. */
LmInt LmTagTableFind(const LmTagTable *t, const char *name)
{
  for (LmInt i = 0; i < t->n; i++)
    if (!strcmp(t->name[i], name)) return t->id[i];
  return -1;
}

/* LmTagTableSetStandard - name tag id by lumen's convention: 1 wall, 2 inlet, 2+k outlet_k. */
PetscErrorCode LmTagTableSetStandard(LmTagTable *t, LmInt id)
{
  char name[LM_TAG_NAME_LEN];

  PetscFunctionBegin;
  if (id == LM_TAG_WALL) PetscCall(PetscStrncpy(name, "wall", sizeof(name)));
  else if (id == LM_TAG_INLET) PetscCall(PetscStrncpy(name, "inlet", sizeof(name)));
  else PetscCall(PetscSNPrintf(name, sizeof(name), "outlet_%d", (int)(id - LM_TAG_OUTLET0)));
  PetscCall(LmTagTableSet(t, id, name));
  PetscFunctionReturn(0);
}
