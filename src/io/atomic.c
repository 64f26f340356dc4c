/* Atomic output: write to a temporary file in the destination's folder, then rename(2) it onto the
 * destination.  rename is atomic within one file system (POSIX), so readers of the destination see
 * either the old file or the complete new one, and a failed or interrupted writer leaves nothing
 * behind (the temporary is removed on failure).  With -io_fsync the data is flushed to disk before the
 * rename (slower; protects against power loss). */
#include "iopriv.h"
#include <errno.h>
#include <fcntl.h>
#include <stdlib.h>
#include <sys/mman.h>
#include <sys/stat.h>
#include <unistd.h>

/* LmFileOpenAtomic - open a temporary file "<path>.tmpXXXXXX" beside path for writing.
   Input: path, mode ("w" or "wb"; both binary-safe on POSIX).  Output: f (f->fp the stream).
   The temporary gets the permissions a plain fopen would give (0666 & ~umask).  Not collective. */
PetscErrorCode LmFileOpenAtomic(const char *path, const char *mode, LmOutFile *f)
{
  int    fd;
  mode_t um;

  PetscFunctionBegin;
  PetscCall(PetscMemzero(f, sizeof(*f)));
  PetscCheck(path && path[0], PETSC_COMM_SELF, PETSC_ERR_ARG_WRONG, "output file name is empty");
  PetscCheck(strlen(path) + 12 < sizeof(f->tmp), PETSC_COMM_SELF, PETSC_ERR_ARG_WRONG, "%s: output path is too long", path);
  PetscCheck(mode && mode[0] == 'w', PETSC_COMM_SELF, PETSC_ERR_ARG_WRONG, "%s: atomic output needs mode \"w\" or \"wb\", not \"%s\"", path, mode ? mode : "(null)");
  PetscCall(PetscStrncpy(f->path, path, sizeof(f->path)));
  PetscCall(PetscSNPrintf(f->tmp, sizeof(f->tmp), "%s.tmpXXXXXX", path));
  fd = mkstemp(f->tmp);
  PetscCheck(fd >= 0, PETSC_COMM_SELF, PETSC_ERR_FILE_OPEN, "%s: cannot create a file beside it (%s)", path, strerror(errno));
  um = umask(0);
  umask(um);
  (void)fchmod(fd, 0666 & ~um);
  f->fp = fdopen(fd, "w");
  if (!f->fp) {
    int e = errno;
    close(fd);
    unlink(f->tmp);
    f->tmp[0] = 0;
    SETERRQ(PETSC_COMM_SELF, PETSC_ERR_FILE_OPEN, "%s: cannot open for writing (%s)", path, strerror(e));
  }
  PetscFunctionReturn(0);
}

/* LmFileCommit - flush and close the temporary file and rename it onto the destination.
   On any failure (write error, disk full, rename) the temporary is removed and an error naming the
   destination is returned.  Option -io_fsync: fsync before the rename.  Not collective. */
PetscErrorCode LmFileCommit(LmOutFile *f)
{
  PetscBool dosync = PETSC_FALSE;
  int       bad = 0, e = 0;

  PetscFunctionBegin;
  PetscCheck(f->fp, PETSC_COMM_SELF, PETSC_ERR_ARG_WRONGSTATE, "%s: output file is not open", f->path);
  PetscCall(PetscOptionsGetBool(NULL, NULL, "-io_fsync", &dosync, NULL));
  if (fflush(f->fp) != 0 || ferror(f->fp)) bad = 1, e = errno;
  if (!bad && dosync && fsync(fileno(f->fp)) != 0) bad = 1, e = errno;
  if (fclose(f->fp) != 0 && !bad) bad = 1, e = errno;
  f->fp = NULL;
  if (!bad && rename(f->tmp, f->path) != 0) bad = 2, e = errno;
  if (bad) {
    unlink(f->tmp);
    f->tmp[0] = 0;
    SETERRQ(PETSC_COMM_SELF, PETSC_ERR_FILE_WRITE, "%s: %s (%s)", f->path, bad == 1 ? "writing failed" : "cannot move the finished file into place", strerror(e));
  }
  f->tmp[0] = 0;
  PetscFunctionReturn(0);
}

/* LmFileAbort - close and remove the temporary file (the destination is left untouched).
   Safe to call on a file that was never opened or was already committed.  Not collective. */
PetscErrorCode LmFileAbort(LmOutFile *f)
{
  PetscFunctionBegin;
  if (f->fp) fclose(f->fp);
  f->fp = NULL;
  if (f->tmp[0]) unlink(f->tmp);
  f->tmp[0] = 0;
  PetscFunctionReturn(0);
}

PetscErrorCode LmIoCheckWrite(FILE *fp, const char *path)
{
  PetscFunctionBegin;
  PetscCheck(!ferror(fp), PETSC_COMM_SELF, PETSC_ERR_FILE_WRITE, "%s: writing failed (%s)", path, strerror(errno));
  PetscFunctionReturn(0);
}

PetscErrorCode LmIoWriteAtomic(const char *path, const char *mode, LmIoWriteBody body, void *ctx)
{
  LmOutFile      f;
  PetscErrorCode ierr;
  char          *vbuf = NULL;

  PetscFunctionBegin;
  PetscCall(LmFileOpenAtomic(path, mode, &f));
  PetscCall(PetscMalloc1(1 << 20, &vbuf));
  setvbuf(f.fp, vbuf, _IOFBF, 1 << 20);
  ierr = body(f.fp, path, ctx);
  if (!ierr) ierr = LmIoCheckWrite(f.fp, path);
  if (ierr) {
    PetscCall(LmFileAbort(&f));
    PetscCall(PetscFree(vbuf));
    PetscCall(ierr);
  }
  ierr = LmFileCommit(&f); /* closes the stream before its buffer is freed */
  PetscCall(PetscFree(vbuf));
  PetscCall(ierr);
  PetscFunctionReturn(0);
}

PetscErrorCode LmIoReadFile(const char *path, char **buf, size_t *len)
{
  FILE       *fp;
  struct stat st;
  char       *b;
  size_t      n, got;

  PetscFunctionBegin;
  *buf = NULL;
  *len = 0;
  PetscCheck(stat(path, &st) == 0, PETSC_COMM_SELF, PETSC_ERR_FILE_OPEN, "%s: cannot open (%s)", path, strerror(errno));
  PetscCheck(!S_ISDIR(st.st_mode), PETSC_COMM_SELF, PETSC_ERR_FILE_OPEN, "%s: is a folder, not a mesh file", path);
  fp = fopen(path, "rb");
  PetscCheck(fp, PETSC_COMM_SELF, PETSC_ERR_FILE_OPEN, "%s: cannot open (%s)", path, strerror(errno));
  n = (size_t)st.st_size;
  if (PetscMalloc1(n + 1, &b)) {
    fclose(fp);
    SETERRQ(PETSC_COMM_SELF, PETSC_ERR_MEM, "%s: cannot allocate %zu bytes to read it", path, n);
  }
  got = n ? fread(b, 1, n, fp) : 0;
  fclose(fp);
  if (got != n) {
    PetscCall(PetscFree(b));
    SETERRQ(PETSC_COMM_SELF, PETSC_ERR_FILE_READ, "%s: read %zu of %zu bytes", path, got, n);
  }
  b[n] = 0;
  *buf = b;
  *len = n;
  PetscFunctionReturn(0);
}

PetscErrorCode LmIoMapFile(const char *path, char **buf, size_t *len, PetscBool *mapped)
{
  struct stat st;
  int         fd;
  void       *p;

  PetscFunctionBegin;
  *buf    = NULL;
  *len    = 0;
  *mapped = PETSC_FALSE;
  PetscCheck(stat(path, &st) == 0, PETSC_COMM_SELF, PETSC_ERR_FILE_OPEN, "%s: cannot open (%s)", path, strerror(errno));
  PetscCheck(!S_ISDIR(st.st_mode), PETSC_COMM_SELF, PETSC_ERR_FILE_OPEN, "%s: is a folder, not a mesh file", path);
  if (st.st_size > 0 && S_ISREG(st.st_mode)) {
    fd = open(path, O_RDONLY);
    PetscCheck(fd >= 0, PETSC_COMM_SELF, PETSC_ERR_FILE_OPEN, "%s: cannot open (%s)", path, strerror(errno));
#ifdef MAP_POPULATE
    p = mmap(NULL, (size_t)st.st_size, PROT_READ, MAP_PRIVATE | MAP_POPULATE, fd, 0);
#else
    p = mmap(NULL, (size_t)st.st_size, PROT_READ, MAP_PRIVATE, fd, 0);
#endif
    close(fd);
    if (p != MAP_FAILED) {
      *buf    = (char *)p;
      *len    = (size_t)st.st_size;
      *mapped = PETSC_TRUE;
      PetscFunctionReturn(0);
    }
  }
  PetscCall(LmIoReadFile(path, buf, len));
  PetscFunctionReturn(0);
}

PetscErrorCode LmIoUnmapFile(char *buf, size_t len, PetscBool mapped)
{
  PetscFunctionBegin;
  if (mapped) munmap(buf, len);
  else PetscCall(PetscFree(buf));
  PetscFunctionReturn(0);
}
