/*
 * sweep.h - gyro-bench's commands that need no bus: tradeoff (the speed-accuracy trade of
 * a scene over seeded runs, tradeoff.h), merge (job files into a summary), calibrate (the
 * intervals' coverage and bias, calib.h), map (the calibration map, grid.h) and plan (the record
 * length for a target half-width, plan.h). Each takes its command line with the subcommand as
 * argv[0] (benchopts_parse_sweep()) and returns the program's exit status: 0; 1 a --check failed
 * (calibrate); 2 usage or scene error; 3 I/O error.
 */
#ifndef GB_SWEEP_H
#define GB_SWEEP_H

/**
 * sweep_tradeoff() - "tradeoff SCENE [options]": run the settings' jobs (or print them,
 * --jobs; or one, --only S:R) and write the summary; @self is the program, for --jobs.
 * Return: the exit status.
 */
int sweep_tradeoff(int argc, char **argv, const char *self);

/** sweep_merge() - "merge DIR": the summary of the job files in DIR. Return: exit status. */
int sweep_merge(int argc, char **argv);

/**
 * sweep_calibrate() - "calibrate SCENE [options]": seeded runs of the scene, then the
 * coverage and bias table on stdout. Return: the exit status.
 */
int sweep_calibrate(int argc, char **argv);

/**
 * sweep_map() - "map [GRID] [options]": the calibration map (grid.h, gridstat.h) over the
 * default grid or GRID's cells: runs, table on stdout, DIR/map.tsv, map.txt, map.png;
 * with --check exit 1 when a cell misses a target. Return: the exit status.
 */
int sweep_map(int argc, char **argv);

/**
 * sweep_plan() - "plan SCENE --target T=P% ...": the record length each target needs,
 * the analysis time and the bus load, on stdout. Return: the exit status.
 */
int sweep_plan(int argc, char **argv);

#endif
