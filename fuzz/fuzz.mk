# fuzz/fuzz.mk -- coverage-guided fuzzing (libFuzzer, clang from Debian) of
# the gmsh reader and the option parser; included by the Makefile.
#
#   make fuzz [FUZZ_TIME=S]   each target S seconds (default 60), ASan+UBSan;
#                             every crash/hang/leak input goes to tests/corpus/<target>/
#   make test / make asan     replay tests/corpus/ with $(BUILD)/fuzz/replay_* (tests/corpus_replay.sh)
FUZZ_TIME  ?= 60
FUZZ_BUILD ?= build-fuzz
FUZZ_CC    ?= clang
FUZZ_FLAGS := -std=c11 -D_POSIX_C_SOURCE=200809L -O1 -g -Iinclude -Ikernels \
              -fsanitize=fuzzer,address,undefined -fno-sanitize-recover=undefined
FUZZ_SRC_msh    := src/msh_read.c src/mesh.c src/mesh_geometry.c src/common.c
FUZZ_SRC_params := src/params.c src/common.c
FUZZ_SEEDS_msh    := meshes/sphere_1.msh tests/data/tetra_sparse_v41.msh tests/data/bad
FUZZ_SEEDS_params := fuzz/seeds/params
REPLAY_BIN := $(BUILD)/fuzz/replay_msh $(BUILD)/fuzz/replay_params

all: $(REPLAY_BIN)

$(BUILD)/fuzz/replay_%: fuzz/fuzz_%.c fuzz/replay.c $(LIB) $(HDRS)
	@mkdir -p $(@D)
	$(CC) $(ALL_CFLAGS) $(ALL_LDFLAGS) -o $@ fuzz/replay.c $< $(LIB) $(LDLIBS)

$(FUZZ_BUILD)/fuzz_%: fuzz/fuzz_%.c $(HDRS)
	@mkdir -p $(@D)
	$(FUZZ_CC) $(FUZZ_FLAGS) -o $@ $< $(FUZZ_SRC_$*) -lm

.PHONY: fuzz
fuzz:
	@sh scripts/install-deps.sh fuzz
	@$(MAKE) --no-print-directory $(FUZZ_BUILD)/fuzz_msh $(FUZZ_BUILD)/fuzz_params
	@sh fuzz/run_fuzz.sh $(FUZZ_BUILD) $(FUZZ_TIME) msh "$(FUZZ_SEEDS_msh)" params "$(FUZZ_SEEDS_params)"
