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
 */
#ifndef GB_INFILE_H
#define GB_INFILE_H

#include <stddef.h>
#include <stdio.h>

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
