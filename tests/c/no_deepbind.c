/* no_deepbind.c: CasADi under AddressSanitizer (tests/c/sanitize.py --pytest).
 *
 * CasADi loads its plugins with dlopen(..., RTLD_DEEPBIND), which the sanitizer
 * runtimes refuse (they abort the process). Preloaded before them, this dlopen
 * drops the flag and calls theirs. Its constructor sets LD_PRELOAD to
 * $SANITIZE_CHILD_PRELOAD (the sanitizer runtimes alone), so that the programs the
 * process starts (sanitized C hosts, Python) get the runtimes first, as they require. */
#define _GNU_SOURCE
#include <dlfcn.h>
#include <stdlib.h>

void *dlopen(const char *file, int mode) {
    static void *(*next)(const char *, int);
    if (!next) *(void **)&next = dlsym(RTLD_NEXT, "dlopen");
    return next(file, mode & ~RTLD_DEEPBIND);
}

__attribute__((constructor)) static void preload_for_children(void) {
    const char *runtimes = getenv("SANITIZE_CHILD_PRELOAD");
    if (runtimes) setenv("LD_PRELOAD", runtimes, 1);
}
