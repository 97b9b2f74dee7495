/* fuzz_scene.c — libFuzzer harness for the scene loader (src/scene/scene_file.c).
 *
 * Every input is a scene file, read from memory through fmemopen.  The
 * loader must never crash, leak or read out of bounds (ASan, UBSan), and
 * every refusal must name its file and a line ("fuzz.ini:N: ...") or the
 * file itself ("fuzz.ini: ..."): an error without a place is a finding.
 * Build and run: tests/fuzz/run [SECONDS] (clang's libFuzzer). */
#define _GNU_SOURCE
#include <stdint.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "scene_file.h"

int LLVMFuzzerTestOneInput(const uint8_t *data, size_t size)
{
  FILE *fp = fmemopen((void *)data, size, "r");
  if (!fp) return 0;
  static scene sc;
  char err[1400] = "";
  if (balloon_scene_load_stream(fp, "fuzz.ini", &sc, err, sizeof err) != 0 && strncmp(err, "fuzz.ini:", 9) != 0) {
    fprintf(stderr, "an error without its place: %s\n", err);
    abort();
  }
  fclose(fp);
  return 0;
}
