/* glissando — the file stage in one include: CSV tables (table.h),
 * schedule files (schedule_csv.h) and atomic outputs (output.h). Each
 * header can be included on its own; this one is kept for programs that
 * want all three. */
#ifndef GLISSANDO_IO_H
#define GLISSANDO_IO_H

#include "glissando/output.h"
#include "glissando/schedule_csv.h"
#include "glissando/table.h"

#endif
