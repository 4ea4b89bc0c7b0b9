# gyrobench - build, test, demo.
#
#   make          build bin/gyro-sim, bin/gyro-analyze, bin/gyro-bench (strict warnings)
#   make demo     install what is missing, build, bring up vcan (native or sandbox), run the quick scene
#   make test     the same set-up, then unit tests (ASan+UBSan) and the vcan integration tests
#   make test-build  the set-up and build half of make test: packages, programs, tests, fuzzers
#   make check-fresh  make demo and make test-build as root in a fresh minimal Debian 12 chroot
#   make soak     three gyros over vcan for >= 10 min (SOAK_S), nothing lost, peak RSS reported
#   make check-extremes  the exact estimator on 2^31 counts (4 GiB RAM, about a minute)
#   make bench    speed, side by side with references and bounds (docs/benchmarks.md; ~11 min;
#                 ALLANTOOLS=DIR: the whole process against a checkout of allantools too)
#   make bench-large  the AVAR at 1e9 counts too (2 GB input + 8 GB textbook phase)
#   make check-stats     interval coverage and bias over 200 seeds (quick.ini, calib-b.ini)
#                        and the calibration map (gyro-bench map, docs/calibration-map.md)
#   make format   clang-format every C file in place
#
# Libraries come from pkg-config; every object lands in build/, binaries in bin/.

CC       ?= cc
PKGS     := gsl jansson inih libsocketcan libxml-2.0
PKG_CFLAGS := $(shell pkg-config --cflags $(PKGS) 2>/dev/null)
PKG_LIBS   := $(shell pkg-config --libs $(PKGS) 2>/dev/null)
CMOCKA_LIBS := $(shell pkg-config --libs cmocka 2>/dev/null)

WARN     := -std=c11 -Wall -Wextra -Wshadow -Wconversion -Wstrict-prototypes \
            -Wmissing-prototypes -Wformat=2 -Wundef -Wpointer-arith -Wvla
ifeq ($(WERROR),1)
WARN     += -Werror
endif
HARDEN   := -D_FORTIFY_SOURCE=2 -fstack-protector-strong -fPIE
HARDEN_LD := -pie -Wl,-z,relro,-z,now
VERSION  := 0.1.0
DEFS     := -D_GNU_SOURCE -DGB_VERSION='"$(VERSION)"'

# Layers, bottom to top; each one is a folder and an archive, and may include only its own
# headers and those of the layers below it. Every include names its folder
# ("core/frame.h"); a source in layer L is compiled against build/inc/L, a view that holds
# only the folders L may see, so a wrong-way include fails to compile. Tests, fuzz targets
# and benchmarks see every layer (build/inc/tests).
LAYERS        := core sim analysis bench
VIEW_core     := core
VIEW_sim      := core sim
VIEW_analysis := core sim analysis
VIEW_bench    := core sim analysis bench
VIEW_tests    := $(VIEW_bench)
VIEWS         := build/inc/.views
layer_inc      = -Ibuild/inc/$(if $(filter $(LAYERS),$(firstword $(subst /, ,$(1)))),$(firstword $(subst /, ,$(1))),tests)

CFLAGS_REL  := -O2 -g $(WARN) $(HARDEN) $(DEFS) $(PKG_CFLAGS) -MMD -MP
CFLAGS_SAN  := -O1 -g -fno-omit-frame-pointer -fsanitize=address,undefined \
               -fno-sanitize-recover=undefined $(WARN) $(DEFS) $(PKG_CFLAGS) -MMD -MP
LDLIBS_ALL  := $(PKG_LIBS) -lm

MAIN_SRC := $(wildcard $(addsuffix /gyro-*.c,$(LAYERS)))
LIB_SRC  := $(filter-out $(MAIN_SRC),$(wildcard $(addsuffix /*.c,$(LAYERS))))
TEST_SRC := $(wildcard tests/unit/test_*.c)
TEST_HELP := tests/unit/testutil.c
TEST_HELP_OBJ := build/san/tests/testutil.o

REL_OBJ  := $(patsubst %.c,build/rel/%.o,$(LIB_SRC))
SAN_OBJ  := $(patsubst %.c,build/san/%.o,$(LIB_SRC))
BINS     := $(patsubst %.c,bin/%,$(notdir $(MAIN_SRC)))
TESTS    := $(patsubst tests/unit/%.c,build/san/tests/%,$(TEST_SRC))

# The archives a program of layer L links, top-down: L's own, then each layer below it.
below_core     := core
below_sim      := sim core
below_analysis := analysis sim core
below_bench    := bench analysis sim core
REL_LIBS  = $(patsubst %,build/rel/lib%.a,$(below_$(1)))
SAN_LIBS  := $(patsubst %,build/san/lib%.a,$(below_bench))
REL_ALL   := $(call REL_LIBS,bench)

.PHONY: all demo test unit deps format clean check-extremes check-select check-stats fuzz man install \
        uninstall bench bench-large soak test-build check-fresh
.DEFAULT_GOAL := all

all: $(BINS)

$(VIEWS): Makefile
	@rm -rf build/inc
	@for v in $(LAYERS) tests; do \
	  case $$v in core) see="$(VIEW_core)";; sim) see="$(VIEW_sim)";; \
	    analysis) see="$(VIEW_analysis)";; *) see="$(VIEW_bench)";; esac; \
	  mkdir -p build/inc/$$v; \
	  for d in $$see; do ln -s ../../../$$d build/inc/$$v/$$d; done; \
	done
	@touch $@

build/rel/%.o: %.c | $(VIEWS)
	@mkdir -p $(dir $@)
	$(CC) $(CFLAGS_REL) $(call layer_inc,$*) -c $< -o $@

build/san/%.o: %.c | $(VIEWS)
	@mkdir -p $(dir $@)
	$(CC) $(CFLAGS_SAN) $(call layer_inc,$*) -c $< -o $@

define layer_archive
build/rel/lib$(1).a: $$(filter build/rel/$(1)/%,$$(REL_OBJ))
	@rm -f $$@
	ar rcs $$@ $$^
build/san/lib$(1).a: $$(filter build/san/$(1)/%,$$(SAN_OBJ))
	@rm -f $$@
	ar rcs $$@ $$^
bin/%: build/rel/$(1)/%.o $$(call REL_LIBS,$(1))
	@mkdir -p bin
	$$(CC) $$(HARDEN_LD) -o $$@ $$< $$(call REL_LIBS,$(1)) $$(LDLIBS_ALL)
endef
$(foreach l,$(LAYERS),$(eval $(call layer_archive,$(l))))

# A unit test: its object (one dependency file per source), the helpers, every archive.
build/san/tests/%.o: tests/unit/%.c | $(VIEWS)
	@mkdir -p $(dir $@)
	$(CC) $(CFLAGS_SAN) -Ibuild/inc/tests -Itests/unit -c $< -o $@

build/san/tests/%: build/san/tests/%.o $(TEST_HELP_OBJ) $(SAN_LIBS)
	$(CC) $(CFLAGS_SAN) -o $@ $< $(TEST_HELP_OBJ) $(SAN_LIBS) $(LDLIBS_ALL) $(CMOCKA_LIBS)

deps:
	@scripts/deps.sh test

# The demo sends the 2-minute quick scene at 4x real time (30 s; the one-CPU sandbox keeps
# those deadlines, at 8x it falls behind).
demo:
	@scripts/deps.sh demo
	@$(MAKE) --no-print-directory all
	@mkdir -p build
	./vcan-setup --auto vcan0 -- bin/gyro-bench run config/quick.ini --iface vcan0 --speed 4 \
		--report build/demo-report.json

# make test = make test-build (every package, program, unit test and fuzz target), then
# the suite; check-fresh runs the build half on a fresh machine.
test-build: deps
	@$(MAKE) --no-print-directory WERROR=1 all $(TESTS) $(FUZZ_BINS)

test: test-build
	@scripts/run-tests.sh $(TESTS)

# A fresh minimal Debian 12 root (debootstrap minbase + make + git, as root in a chroot)
# gets HEAD's committed tree and runs make demo and make test-build in it (about 3 min;
# 6 min the first time, when the minbase tarball and the .debs get cached).
check-fresh:
	@scripts/check-fresh.sh

unit: $(TESTS)
	@scripts/run-tests.sh --unit-only $(TESTS)

# The soak test (tests/integration/test_soak.sh): SOAK_S seconds of wall time at least,
# three gyros at 256 Hz paced at SOAK_SPEED x real time; make test runs a 60 s version.
SOAK_S     ?= 600
SOAK_SPEED ?= 4
soak: deps
	@$(MAKE) --no-print-directory WERROR=1 all
	GB_SOAK_S=$(SOAK_S) GB_SOAK_SPEED=$(SOAK_SPEED) ./vcan-setup --auto vcan0 -- \
		tests/integration/test_soak.sh

# The exact estimator at n = 2^31 counts (4 GiB): release flags, no sanitizers, ~1 min.
build/rel/check_extremes: tests/extremes/check_extremes.c tests/perf/measure.c $(REL_ALL) | $(VIEWS)
	@mkdir -p $(dir $@)
	$(CC) $(CFLAGS_REL) -Ibuild/inc/tests -Itests/perf $(HARDEN_LD) -o $@ $< tests/perf/measure.c \
		$(REL_ALL) $(LDLIBS_ALL)

check-extremes: build/rel/check_extremes
	build/rel/check_extremes

# The false-inclusion rate of --fit auto per absent term over seeded scenes (check_select.c).
CHECK_SELECT_RUNS ?= 200
build/rel/check_select: tests/stats/check_select.c $(REL_ALL) | $(VIEWS)
	@mkdir -p $(dir $@)
	$(CC) $(CFLAGS_REL) -Ibuild/inc/tests -o $@ $< $(REL_ALL) $(LDLIBS_ALL)

check-select: build/rel/check_select
	build/rel/check_select $(CHECK_SELECT_RUNS)

# Man pages: help2man from each program's --help and --version plus man/NAME.h2m (name,
# description, examples, exit status). Kept in the repo; tests/integration/test_man.sh
# regenerates them and fails when a page no longer matches its program's --help.
MAN_NAMES := gyro-sim gyro-analyze gyro-bench vcan-setup
MAN_PAGES := $(patsubst %,man/%.1,$(MAN_NAMES))
MAN_EPOCH := 1797033600 # the pages' date, fixed so that they are reproducible
MAN_DIR   ?= man

man: $(BINS)
	@mkdir -p $(MAN_DIR)
	@for p in $(MAN_NAMES); do \
	  exe=bin/$$p; [ $$p = vcan-setup ] && exe=./vcan-setup; \
	  SOURCE_DATE_EPOCH=$(MAN_EPOCH) help2man --no-info --include=man/$$p.h2m \
	    --output=$(MAN_DIR)/$$p.1 $$exe || exit 1; \
	done

# make install [PREFIX=/usr/local] [DESTDIR=]: programs, vcan-setup, man pages, the preset
# scenes, the DBC and the README.
PREFIX  ?= /usr/local
DESTDIR ?=
SHARE   := $(DESTDIR)$(PREFIX)/share

install: $(BINS)
	install -d $(DESTDIR)$(PREFIX)/bin $(SHARE)/man/man1 $(SHARE)/gyrobench/config \
	  $(SHARE)/doc/gyrobench
	install -m 0755 $(BINS) vcan-setup $(DESTDIR)$(PREFIX)/bin/
	install -m 0644 $(MAN_PAGES) $(SHARE)/man/man1/
	install -m 0644 config/*.ini $(wildcard config/*.csv) $(SHARE)/gyrobench/config/
	install -m 0644 core/gyrobench.dbc $(SHARE)/gyrobench/
	install -m 0644 README.md $(SHARE)/doc/gyrobench/
	install -d $(SHARE)/doc/gyrobench/docs
	install -m 0644 docs/*.md $(SHARE)/doc/gyrobench/docs/

uninstall:
	rm -f $(patsubst bin/%,$(DESTDIR)$(PREFIX)/bin/%,$(BINS)) $(DESTDIR)$(PREFIX)/bin/vcan-setup
	rm -f $(patsubst man/%,$(SHARE)/man/man1/%,$(MAN_PAGES))
	rm -rf $(SHARE)/gyrobench $(SHARE)/doc/gyrobench
# The calibration of the 95 % intervals (bench/calib.h): 200 seeded runs of each scene,
# 200 bootstrap replicas, on all cores; exit 1 when a term fails the binomial or bias check.
# About 5 min of CPU; the tables land in build/check-stats/*.txt too.
CHECK_STATS_RUNS ?= 200
# The map: 129 cells x 80 runs x ~0.32 s of CPU per run (80 replicas, mean record 210 s at
# 256 Hz; measured with tests/integration/test_map.sh: 45 s CPU for 250 runs of 120 s) =
# ~3300 s of CPU: ~28 min on 2 cores.
MAP_RUNS ?= 80
MAP_BOOTSTRAP ?= 80
check-stats: all
	@mkdir -p build/check-stats
	bin/gyro-bench calibrate config/quick.ini --runs $(CHECK_STATS_RUNS) --check \
		--out build/check-stats/quick >build/check-stats/quick.txt; st=$$?; \
		cat build/check-stats/quick.txt; exit $$st
	bin/gyro-bench calibrate config/calib-b.ini --runs $(CHECK_STATS_RUNS) --check \
		--out build/check-stats/calib-b >build/check-stats/calib-b.txt; st=$$?; \
		cat build/check-stats/calib-b.txt; exit $$st
	bin/gyro-bench map --runs $(MAP_RUNS) --bootstrap $(MAP_BOOTSTRAP) --workers 2 --check \
		--out build/check-stats/map >build/check-stats/map.txt; st=$$?; \
		cat build/check-stats/map.txt; exit $$st

# libFuzzer targets (clang): the frame decoders via the stream, the log reader, the scene
# parser, the CSV/raw reader. Each runs FUZZ_TIME seconds from its seeds (tests/fuzz/seeds,
# config/ for scenes) into a corpus under build/fuzz; crashes land in build/fuzz/crashes
# and belong in tests/fuzz/regress/TARGET/ once fixed (every file there is re-run first).
FUZZ_TIME ?= 60
FUZZ_CC   ?= clang
FUZZ_TARGETS := frame logread scene csv
FUZZ_FLAGS := -g -O1 -fno-omit-frame-pointer -fsanitize=address,undefined \
              -fno-sanitize-recover=undefined -std=c11 -D_GNU_SOURCE -DGB_VERSION='"$(VERSION)"' \
              $(PKG_CFLAGS)
FUZZ_OBJ := $(patsubst %.c,build/fuzz/obj/%.o,$(LIB_SRC))
FUZZ_BINS := $(patsubst %,build/fuzz/fuzz_%,$(FUZZ_TARGETS))
.SECONDARY: $(FUZZ_OBJ) $(TESTS:=.o) $(TEST_HELP_OBJ)

build/fuzz/obj/%.o: %.c | $(VIEWS)
	@mkdir -p $(dir $@)
	$(FUZZ_CC) $(FUZZ_FLAGS) $(call layer_inc,$*) -fsanitize=fuzzer-no-link -c $< -o $@

build/fuzz/fuzz_%: tests/fuzz/fuzz_%.c $(FUZZ_OBJ) | $(VIEWS)
	$(FUZZ_CC) $(FUZZ_FLAGS) -Ibuild/inc/tests -fsanitize=fuzzer -o $@ $< $(FUZZ_OBJ) $(LDLIBS_ALL)

fuzz: $(FUZZ_BINS)
	@scripts/fuzz.sh $(FUZZ_TIME) $(FUZZ_TARGETS)
# Benchmarks (docs/benchmarks.md): release flags, no sanitizers; the vcan part runs in vcan-setup.
build/rel/bench_perf: tests/perf/bench_perf.c tests/perf/measure.c $(REL_ALL) | $(VIEWS)
	@mkdir -p $(dir $@)
	$(CC) $(CFLAGS_REL) -Ibuild/inc/tests -Itests/perf $(HARDEN_LD) -o $@ $< tests/perf/measure.c \
		$(REL_ALL) $(LDLIBS_ALL)

bench: build/rel/bench_perf
	@scripts/deps.sh bench
	@$(MAKE) --no-print-directory all
	build/rel/bench_perf
	./vcan-setup --auto vcan0 -- tests/perf/bench_vcan.sh
	tests/perf/bench_allantools.sh

bench-large: build/rel/bench_perf
	build/rel/bench_perf --sizes 1e7,1e8,1e9 --only avar

format:
	clang-format -i $$(git ls-files '*.c' '*.h')

clean:
	rm -rf build bin

-include $(REL_OBJ:.o=.d) $(SAN_OBJ:.o=.d) $(patsubst %.c,build/rel/%.d,$(MAIN_SRC)) \
  $(TESTS:=.d) $(TEST_HELP_OBJ:.o=.d) build/rel/check_extremes.d build/rel/check_select.d build/rel/bench_perf.d
