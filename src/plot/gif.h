/* gif.h — animated GIFs from RGB frames (giflib): a global palette the
 * frames' pixels are matched to (exactly, for pictures drawn in that
 * palette without anti-aliasing; the nearest colour otherwise, counted),
 * looping, a fixed delay between frames, written to a stdio stream. */
#ifndef BALLOON_CLI_GIF_H
#define BALLOON_CLI_GIF_H

#include <stdio.h>

typedef struct gif_writer gif_writer;

/* W × H frames, palette colours (RGB triples, at most 256), delay_cs
 * hundredths of a second per frame.  NULL on failure, with why filled. */
gif_writer *gif_open(FILE *fp, int W, int H, const unsigned char *palette, int colours, int delay_cs, char *why,
                     size_t whylen);

/* A frame: W × H pixels, 3 bytes each, rows from the top.  0 or −1. */
int gif_frame(gif_writer *g, const unsigned char *rgb);

/* The pixels so far that were not a palette colour (mapped to the nearest). */
long gif_unmatched(const gif_writer *g);

/* Ends the file and frees g (also after a failure).  0 or −1. */
int gif_close(gif_writer *g);

#endif
