/*
 * infile.h - the programs' input files, opened and read within bounds (issue 13).
 *
 * Every file a program reads (a scene, a --log, a --csv or --raw record, a profile's
 * `file`, --typical) is a regular file: it is opened without blocking (a FIFO with no
 * writer cannot hang open()) and refused unless fstat() says S_ISREG. A FIFO, a
 * character device (/dev/zero, /dev/urandom: endless, and a line without end would have
 * grown without bound), a socket or a directory is refused with a message saying what it
 * is; a live stream of frames is read with --iface, not through a file. (Standard input,
 * '-', is not an input of these programs.)
 * Text is read one bounded line at a time (infile_line()): a line longer than the
 * reader's documented maximum is an error at that line, found without buffering the rest.
 * Large text (a CSV record, a candump log) is read through struct infile_lines instead:
 * the same bounds, but in blocks of INFILE_BLOCK bytes with the lines found by memchr(),
 * at disk speed rather than a byte at a time (docs/benchmarks.md).
 */
#ifndef GB_INFILE_H
#define GB_INFILE_H

#include <stdbool.h>
#include <stddef.h>
#include <stdio.h>

#define INFILE_BLOCK (1u << 20) /* bytes per fread() of struct infile_lines */

/**
 * infile_open() - open @path for reading ("rb") into @out, a regular file only.
 * Return: 0, or -errno: open()'s, -EISDIR a directory, -ESPIPE a FIFO, character
 * device or socket (infile_strerror() says which), -ENOMEM.
 */
int infile_open(const char *path, FILE **out);

/**
 * infile_strerror() - words for infile_open()'s error @err about @path (the kind of a
 * refused file is looked up again): "a FIFO, not a regular file: refused (...)".
 * Return: a static string (overwritten by the next call).
 */
const char *infile_strerror(const char *path, int err);

/**
 * infile_line() - the next line of @f into @buf (@size >= 2): its bytes, the '\n' when
 * there was one, then a NUL; *@len is the byte count (NUL bytes of the line included).
 * A line of more than @size - 2 bytes before its '\n' is -E2BIG, found as soon as it
 * is too long (the stream is then left inside the line).
 * Return: 1 a line, 0 the end of the file, -E2BIG, -EIO a read error.
 */
int infile_line(FILE *f, char *buf, size_t size, size_t *len);

/** A bounded line reader over blocks of a file (infile_lines_open()). Its fields are its own. */
struct infile_lines {
    FILE *f;
    char *buf;         /* INFILE_BLOCK + max + 2 bytes */
    size_t size, max;  /* its size; the most bytes a line may have before its '\n' */
    size_t head, tail; /* the bytes not yet returned: buf[head .. tail) */
    bool eof;          /* fread() found the end */
};

/**
 * infile_lines_open() - read @f's lines through @lr, each at most @max bytes before its
 * '\n' (@max >= 1). Nothing is read yet; @f is the caller's (not closed here), and must not
 * be read otherwise while @lr reads it (the block reader reads ahead).
 * Return: 0, or -EINVAL (@max 0 or huge), -ENOMEM.
 */
int infile_lines_open(struct infile_lines *lr, FILE *f, size_t max);

/**
 * infile_lines_next() - the next line: *@line points to its bytes inside the reader, its
 * '\n' replaced by a NUL (a last line without '\n' is NUL-terminated too); *@len counts the
 * bytes before it (NUL bytes of the line included), *@nl says whether it had its '\n'.
 * The line stays valid until the next call, and the caller may change its bytes.
 * Return: 1 a line; 0 the end of the file; -E2BIG more than max bytes before the '\n',
 * found as soon as they are (the line's rest is not read); -EIO a read error.
 */
int infile_lines_next(struct infile_lines *lr, char **line, size_t *len, bool *nl);

/** infile_lines_close() - release @lr's buffer (not the file); NULL or closed: nothing. */
void infile_lines_close(struct infile_lines *lr);

/**
 * infile_nul_why() - what a line (or file start) @buf of @len bytes holding a NUL byte is,
 * for a message: "UTF-16 text, not UTF-8: convert it (iconv -f UTF-16 -t UTF-8 FILE >NEW)"
 * when it starts with a UTF-16 byte-order mark (FF FE, FE FF) or, in its first 64 bytes
 * (at least 8), has a NUL at every odd or at every even position and none at the others
 * (ASCII as UTF-16LE or BE); else "NUL byte in line; not a text file".
 * Return: a static string.
 */
const char *infile_nul_why(const char *buf, size_t len);

#endif
