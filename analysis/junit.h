/*
 * junit.h - the report as JUnit XML, the format CI servers (Jenkins, GitLab, GitHub
 * actions' test reporters) show as a test result: one testcase per gyro and term.
 *
 *   <testsuites name="gyrobench" tests="4" failures="1" errors="0" skipped="0">
 *     <testsuite name="quick" tests="4" failures="1" errors="0" skipped="0">
 *       <properties><property name="source" value="vcan0"/>
 *                   <property name="seed" value="1"/> ... </properties>
 *       <testcase classname="quick.X" name="N" time="0">            (pass)
 *       <testcase classname="quick.X" name="K" time="0">
 *         <failure type="fail" message="K = 0.131 deg/s/sqrt(s), 95 % interval
 *           [0.104, 0.164] deg/s/sqrt(s), verdict interval (98.31 %, Sidak m = 3)
 *           [0.101, 0.171]: effective truth 0.1 outside it">...</failure>
 *       </testcase>
 *       <testcase classname="quick.Y" name="analysis">             (a gyro not analyzed)
 *         <error type="error" message="why"/></testcase>
 *     </testsuite>
 *   </testsuites>
 *
 * A fail and an unidentifiable term are failures (type "fail" / "unidentifiable"), as
 * they are exit 1; a term without an injected value (characterization) is skipped; a gyro
 * whose analysis failed is one testcase "analysis" with an error; G's correlation time is a
 * testcase "Tc" of its own. A fail is judged on the verdict interval (family-wise, analyze.h);
 * the properties then carry verdict_rule "sidak", verdict_family_m and verdict_level; an
 * unidentifiable term's message names a K/B/R trade-off partner. Every number carries
 * its unit. Each analyzed gyro's goodness of fit (gof.h) is in the properties
 * "fit.GYRO.chi2_dof", ".p", ".replicas", ".worst_deviation" (band half-widths, signed:
 * > 0 the model above the data), ".worst_tau_s" and ".misfit" ("true"/"false"); a term
 * that would pass in a gyro whose model misfits is a failure of type "misfit" (analyze.h:
 * inconclusive, reason model misfit). Written with libxml2's text writer (escaping is the library's job), to
 * PATH.tmp and renamed. tests/data/junit.xsd is the schema the tests validate against.
 */
#ifndef GB_JUNIT_H
#define GB_JUNIT_H

#include "analysis/report.h"

/**
 * junit_write() - the report @r as JUnit XML to @path ("-" = stdout), through outfile.h
 * (a regular file atomically, a device or FIFO in place, a link refused).
 * Return: 0, -ENOMEM, or -errno of the failed file operation (a full device: -ENOSPC).
 */
int junit_write(const char *path, const struct report *r);

#endif
