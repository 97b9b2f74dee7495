/* sundials_flag.h — where a shot or a Newton solve records the name of the
 * CVODES or KINSOL flag it failed with (balloon_last_sundials_flag). */
#ifndef BALLOON_SUNDIALS_FLAG_H
#define BALLOON_SUNDIALS_FLAG_H

void balloon_note_sundials_flag(const char *name);

#endif
