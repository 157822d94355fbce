/* A write() that fails with ENOSPC for mfgp's temporary output files (names containing ".tmp-"):
 * the file-system fault test preloads it (LD_PRELOAD) to play a full disk without mounting one. */
#define _GNU_SOURCE
#include <dlfcn.h>
#include <errno.h>
#include <stdio.h>
#include <string.h>
#include <unistd.h>

ssize_t write(int fd, const void* buf, size_t count) {
  static ssize_t (*real_write)(int, const void*, size_t) = NULL;
  if (real_write == NULL) real_write = (ssize_t(*)(int, const void*, size_t))dlsym(RTLD_NEXT, "write");
  char link[64], target[4096];
  snprintf(link, sizeof link, "/proc/self/fd/%d", fd);
  const ssize_t n = readlink(link, target, sizeof target - 1);
  if (n > 0) {
    target[n] = '\0';
    if (strstr(target, ".tmp-") != NULL) {
      errno = ENOSPC;
      return -1;
    }
  }
  return real_write(fd, buf, count);
}
