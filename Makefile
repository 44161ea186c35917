# dropsheet -- build, run, test, benchmark.  See README.md.
#
#   make            build bin/dropsheet
#   make run        install missing packages, build, run the default scene
#   make test       install missing packages, build, run the test suite
#   make asan       the test suite under AddressSanitizer + UBSan
#   make bench      hyperfine benchmarks -> results/bench/
#   make validate   long validations (convergence studies)
#   make fuzz       libFuzzer on the mesh reader and the option parser (FUZZ_TIME=60 s each)
#   make meshes     regenerate meshes/*.msh from meshes/*.geo with gmsh
#   make clamped-table / isotropic-study / uniaxial-study / speed-accuracy / study-figures
#   make axisym-study  the axisymmetric model against exact answers and the 3D disc
#   make fig1 ... fig9, figures, figures-paper   the paper's figures (mk/figures.mk)
#                                                   studies and figures -> results/
#   make PORTABLE=1 a build without -march=native (build-portable/)
#   make clean

CC       ?= gcc
# make PORTABLE=1: the kernels without -march=native, so that the binary runs
# on any machine of the architecture (in build-portable/; the flags are
# recorded in summary.json, provenance.kernel_cflags)
ifeq ($(PORTABLE),1)
BUILD    ?= build-portable
KERNEL_CFLAGS ?= -O3 -fno-math-errno -fno-trapping-math
endif
BUILD    ?= build
OPT      ?= -O2
WARN     := -Wall -Wextra -Werror -Wshadow -Wno-unused-parameter
CSTD     := -std=c11 -D_POSIX_C_SOURCE=200809L
CFLAGS   ?= $(OPT) -g
ALL_CFLAGS = $(CSTD) $(WARN) $(CFLAGS) -fopenmp -Iinclude -Ikernels $(SANITIZE)
# Vector flags go to kernel files only (BLIS habit): the drivers stay portable.
KERNEL_CFLAGS ?= -O3 -march=native -fno-math-errno -fno-trapping-math
LDLIBS   := -lcholmod -llapacke -lopenblas -lm
LDFLAGS  ?=
ALL_LDFLAGS = $(LDFLAGS) -fopenmp $(SANITIZE)

# likwid markers, optional: make LIKWID=1
ifeq ($(LIKWID),1)
ALL_CFLAGS += -DLIKWID_PERFMON
LDLIBS += -llikwid
endif

SRC_LIB   := $(filter-out src/main.c,$(wildcard src/*.c))
KERN_SRC  := $(wildcard kernels/*.c)
LIB_OBJ   := $(SRC_LIB:%.c=$(BUILD)/%.o) $(KERN_SRC:%.c=$(BUILD)/%.o)
TEST_SRC  := $(wildcard tests/test_*.c)
TEST_BIN  := $(TEST_SRC:tests/%.c=$(BUILD)/tests/%)
TEST_UTIL := $(patsubst tests/%.c,$(BUILD)/tests/%.o,$(filter-out tests/test_%.c,$(wildcard tests/*.c)))
BENCH_SRC := $(wildcard bench/*.c)
BENCH_BIN := $(BENCH_SRC:bench/%.c=$(BUILD)/bench/%)
LIB       := $(BUILD)/libdropsheet.a
HDRS      := $(wildcard include/*.h kernels/*.h tests/*.h)

.PHONY: FORCE
.PHONY: all run test asan bench validate meshes study-figures deps deps-bench clean \
        clamped-table speed-accuracy rigid-study isotropic-study uniaxial-study coupling-study axisym-study \
        convergence lens-band stepping-compare
.DELETE_ON_ERROR:

BIN      ?= bin/dropsheet

all: $(BIN) $(TEST_BIN) $(BENCH_BIN)

$(BIN): $(BUILD)/src/main.o $(LIB)
	@mkdir -p $(@D)
	$(CC) $(ALL_LDFLAGS) -o $@ $^ $(LDLIBS)

$(LIB): $(LIB_OBJ)
	@rm -f $@
	ar rcs $@ $^

$(BUILD)/src/%.o: src/%.c $(HDRS)
	@mkdir -p $(@D)
	$(CC) $(ALL_CFLAGS) -c -o $@ $<

$(BUILD)/kernels/%.o: kernels/%.c $(HDRS)
	@mkdir -p $(@D)
	$(CC) $(ALL_CFLAGS) $(KERNEL_CFLAGS) -c -o $@ $<

$(BUILD)/tests/%.o: tests/%.c $(HDRS)
	@mkdir -p $(@D)
	$(CC) $(ALL_CFLAGS) -c -o $@ $<

$(BUILD)/tests/%: tests/%.c $(TEST_UTIL) $(LIB) $(HDRS)
	@mkdir -p $(@D)
	$(CC) $(ALL_CFLAGS) $(ALL_LDFLAGS) -o $@ $< $(TEST_UTIL) $(LIB) $(LDLIBS)

# the LU schedule model compiles kernels/dense_lu.c into itself: kernel flags
$(BUILD)/bench/bench_lu_model: ALL_CFLAGS += $(KERNEL_CFLAGS)

$(BUILD)/bench/%: bench/%.c $(LIB) $(HDRS)
	@mkdir -p $(@D)
	$(CC) $(ALL_CFLAGS) $(ALL_LDFLAGS) -o $@ $< $(LIB) $(LDLIBS)

# Provenance (src/provenance.c): git commit and compiler flags, rewritten
# only when they change, so nothing is rebuilt for nothing.
$(BUILD)/ds_build_info.h: FORCE
	@mkdir -p $(@D)
	@c=$$(git describe --always --dirty --abbrev=12 2>/dev/null || echo unknown); \
	 printf '#define DS_COMMIT "%s"\n#define DS_CFLAGS "%s"\n#define DS_KERNEL_CFLAGS "%s"\n' \
	   "$$c" '$(subst ",\",$(CC) $(ALL_CFLAGS))' '$(subst ",\",$(KERNEL_CFLAGS))' > $@.new; \
	 if cmp -s $@.new $@; then rm -f $@.new; else mv $@.new $@; fi
$(BUILD)/src/provenance.o: $(BUILD)/ds_build_info.h
$(BUILD)/src/provenance.o: ALL_CFLAGS += -I$(BUILD)
FORCE:

deps:
	@sh scripts/install-deps.sh build

deps-bench:
	@sh scripts/install-deps.sh bench

# The default scene (README.md): clamped sheet, theta_eq = 90, d = 0.02, coarse.
RUN_ARGS ?= --protocol clamped --theta-eq 90 --thickness 0.02 --mesh coarse --out results/run
run: deps
	@$(MAKE) --no-print-directory bin/dropsheet
	./bin/dropsheet run $(RUN_ARGS)

test: deps
	@$(MAKE) --no-print-directory all
	@sh tests/run_tests.sh $(BUILD)

asan: deps
	@$(MAKE) --no-print-directory BUILD=build-asan BIN=build-asan/dropsheet OPT=-O1 \
	  SANITIZE="-fsanitize=address,undefined -fno-omit-frame-pointer -fno-sanitize-recover=undefined" all
	@ASAN_OPTIONS=detect_leaks=1 DS_TEST_QUICK=1 DROPSHEET=build-asan/dropsheet \
	  sh tests/run_tests.sh build-asan

bench: deps-bench
	@$(MAKE) --no-print-directory all
	@sh bench/run_bench.sh $(BUILD)

validate: deps
	@$(MAKE) --no-print-directory all
	@DS_VALIDATE=1 sh tests/run_tests.sh $(BUILD)

# Studies: each writes its table under results/ (minutes on 2 cores).
clamped-table: deps
	@$(MAKE) --no-print-directory bin/dropsheet
	@sh scripts/clamped_table.sh coarse

isotropic-study: deps
	@$(MAKE) --no-print-directory bin/dropsheet
	@sh scripts/isotropic_study.sh

axisym-study: deps
	@$(MAKE) --no-print-directory bin/dropsheet
	@sh scripts/axisym_study.sh

coupling-study: deps
	@$(MAKE) --no-print-directory bin/dropsheet
	@sh scripts/coupling_study.sh

uniaxial-study: deps
	@$(MAKE) --no-print-directory bin/dropsheet
	@sh scripts/uniaxial_study.sh

# sheet spacing at the contact line: lens and clamped on sheet_g1..g4
# (DROPS="coarse fine" adds the fine droplet)
convergence: deps
	@$(MAKE) --no-print-directory bin/dropsheet
	@sh scripts/convergence.sh

# the Neumann lens started from both sides of its contact radius
lens-band: deps
	@$(MAKE) --no-print-directory bin/dropsheet
	@sh scripts/lens_band.sh

# the adaptive step against the fixed-step code: BASE=path of a build of the old code
stepping-compare: deps
	@$(MAKE) --no-print-directory bin/dropsheet
	BASE=$(BASE) sh scripts/stepping_compare.sh

rigid-study: deps
	@$(MAKE) --no-print-directory bin/dropsheet
	@sh scripts/rigid_study.sh

speed-accuracy: deps-bench
	@$(MAKE) --no-print-directory bin/dropsheet
	@sh scripts/speed_accuracy.sh

# Plots of the study tables above (gnuplot): coupling radius, speed-accuracy, ...
study-figures: deps-bench
	@sh scripts/figures.sh

# The paper's figures: make fig1 ... fig9, figures, figures-paper (mk/figures.mk).
include mk/figures.mk

meshes:
	@sh scripts/install-deps.sh meshes
	@sh meshes/generate.sh

clean:
	rm -rf build build-asan build-fuzz build-portable bin
include fuzz/fuzz.mk
