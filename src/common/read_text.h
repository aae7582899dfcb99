/* Private: a whole file read into memory, for the library's readers of
 * small JSON files (and the program's). */
#ifndef GLS_COMMON_READ_TEXT_H
#define GLS_COMMON_READ_TEXT_H

/* Returns the bytes of the file at path, NUL-ended (free with free), or
 * NULL if it cannot be opened or memory runs out. */
char *gls__read_text(const char *path);

#endif
