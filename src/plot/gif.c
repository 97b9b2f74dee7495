/* gif.c — animated GIFs from RGB frames by giflib (see gif.h): the
 * screen descriptor with the global palette, the NETSCAPE2.0 loop block,
 * then per frame a graphics control block (the delay) and the image, its
 * pixels matched to the palette. */
#include "gif.h"

#include <stdbool.h>
#include <stdlib.h>
#include <string.h>

#include <gif_lib.h>

struct gif_writer {
  GifFileType *gf;
  FILE *fp;
  int W, H, colours, delay;
  unsigned char palette[256][3];
  GifPixelType *line;
  long unmatched;
  int failed;
};

static int put_bytes(GifFileType *gf, const GifByteType *bytes, int n)
{
  const gif_writer *g = gf->UserData;
  return (int)fwrite(bytes, 1, (size_t)n, g->fp);
}

gif_writer *gif_open(FILE *fp, int W, int H, const unsigned char *palette, int colours, int delay_cs, char *why,
                     size_t whylen)
{
  if (W < 1 || H < 1 || W > 65535 || H > 65535 || colours < 2 || colours > 256) {
    snprintf(why, whylen, "a GIF of %d x %d pixels and %d colours cannot be made", W, H, colours);
    return NULL;
  }
  gif_writer *g = calloc(1, sizeof *g);
  if (!g || !(g->line = malloc((size_t)W))) {
    free(g);
    snprintf(why, whylen, "out of memory");
    return NULL;
  }
  g->fp = fp;
  g->W = W;
  g->H = H;
  g->colours = colours;
  g->delay = delay_cs;
  memcpy(g->palette, palette, 3 * (size_t)colours);
  int size = 2;   /* the colour table's size: a power of two */
  while (size < colours) size *= 2;
  GifColorType table[256];
  memset(table, 0, sizeof table);
  for (int c = 0; c < colours; c++) table[c] = (GifColorType){palette[3 * c], palette[3 * c + 1], palette[3 * c + 2]};
  int err = 0;
  g->gf = EGifOpen(g, put_bytes, &err);
  ColorMapObject *map = g->gf ? GifMakeMapObject(size, table) : NULL;
  static const GifByteType loop[3] = {1, 0, 0};   /* play for ever */
  const int ok = map && (EGifSetGifVersion(g->gf, true), EGifPutScreenDesc(g->gf, W, H, 8, 0, map) == GIF_OK) &&
                 EGifPutExtensionLeader(g->gf, APPLICATION_EXT_FUNC_CODE) == GIF_OK &&
                 EGifPutExtensionBlock(g->gf, 11, "NETSCAPE2.0") == GIF_OK &&
                 EGifPutExtensionBlock(g->gf, 3, loop) == GIF_OK && EGifPutExtensionTrailer(g->gf) == GIF_OK;
  GifFreeMapObject(map);
  if (!ok) {
    snprintf(why, whylen, "giflib: %s", GifErrorString(g->gf ? g->gf->Error : err));
    gif_close(g);
    return NULL;
  }
  return g;
}

/* the palette index of a pixel: exact, else the nearest (counted) */
static GifPixelType index_of(gif_writer *g, const unsigned char *px, int *last)
{
  const unsigned char *c = g->palette[*last];
  if (c[0] == px[0] && c[1] == px[1] && c[2] == px[2]) return (GifPixelType)*last;
  int best = 0;
  long best_d = -1;
  for (int k = 0; k < g->colours; k++) {
    const long d0 = (long)g->palette[k][0] - px[0], d1 = (long)g->palette[k][1] - px[1],
               d2 = (long)g->palette[k][2] - px[2], d = d0 * d0 + d1 * d1 + d2 * d2;
    if (best_d < 0 || d < best_d) {
      best_d = d;
      best = k;
    }
  }
  if (best_d > 0) g->unmatched++;
  *last = best;
  return (GifPixelType)best;
}

int gif_frame(gif_writer *g, const unsigned char *rgb)
{
  if (g->failed) return -1;
  GraphicsControlBlock gcb = {DISPOSAL_UNSPECIFIED, false, g->delay, NO_TRANSPARENT_COLOR};
  GifByteType ext[4];
  const size_t n = EGifGCBToExtension(&gcb, ext);
  if (EGifPutExtension(g->gf, GRAPHICS_EXT_FUNC_CODE, (int)n, ext) != GIF_OK ||
      EGifPutImageDesc(g->gf, 0, 0, g->W, g->H, false, NULL) != GIF_OK) {
    g->failed = 1;
    return -1;
  }
  int last = 0;
  for (int y = 0; y < g->H; y++) {
    const unsigned char *row = rgb + 3 * (size_t)g->W * y;
    for (int x = 0; x < g->W; x++) g->line[x] = index_of(g, row + 3 * x, &last);
    if (EGifPutLine(g->gf, g->line, g->W) != GIF_OK) {
      g->failed = 1;
      return -1;
    }
  }
  return 0;
}

long gif_unmatched(const gif_writer *g) { return g->unmatched; }

int gif_close(gif_writer *g)
{
  if (!g) return -1;
  int err = 0, rc = g->failed ? -1 : 0;
  if (g->gf && EGifCloseFile(g->gf, &err) != GIF_OK) rc = -1;
  free(g->line);
  free(g);
  return rc;
}
