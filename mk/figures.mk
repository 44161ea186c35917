# The paper's figures (included by Makefile; see results/README.md).
#
#   make fig1 ... fig9   one figure: runs its study's sweep (skipping finished
#                        runs whose inputs are unchanged), then plots it
#   make figures         all nine on the coarse meshes (results/figures/)
#   make figures-paper   all nine on the paper's meshes (results/figures/paper/)
#   make sweeps          only the runs of all studies
# Variables: SET=coarse|paper, JOBS (runs at a time, default 2), THREADS (per
# run, default 1), GRIPS=clamped|sliding (figures 8 and 9, default sliding).
# On a cluster: scripts/slurm/sweep.sbatch runs the same runs files.

SET     ?= coarse
JOBS    ?= 2
GRIPS   ?= sliding
PYTHON  ?= /usr/bin/python3
RUNS_TXT = $(if $(filter paper,$(SET)),runs_paper.txt,runs.txt)
FIGPY    = $(PYTHON) scripts/figures.py --set $(SET) --grips $(GRIPS)

.PHONY: fig1 fig2 fig3 fig4 fig5 fig6 fig7 fig8 fig9 figures figures-paper sweeps \
        deps-figures sweep-clamped sweep-micro sweep-isotropic sweep-uniaxial runs-files

deps-figures:
	@sh scripts/install-deps.sh figures

# The runs files themselves (committed; regenerate after editing the script).
runs-files:
	@sh scripts/make_runs.sh

sweep-clamped sweep-micro sweep-isotropic sweep-uniaxial: sweep-%: deps
	@$(MAKE) --no-print-directory bin/dropsheet
	@sh scripts/sweep.sh results/$*/$(RUNS_TXT) $(JOBS)

# All studies as one queue keeps JOBS busy (uniaxial last: its free-edge
# runs are the long ones, so a shared machine gets the other figures first).
sweeps: deps
	@$(MAKE) --no-print-directory bin/dropsheet
	@cat results/isotropic/$(RUNS_TXT) results/clamped/$(RUNS_TXT) results/micro/$(RUNS_TXT) \
	  results/uniaxial/$(RUNS_TXT) | sh scripts/sweep.sh - $(JOBS)

fig1 fig2: deps-figures
	@$(FIGPY) $@
fig3 fig4: deps-figures sweep-clamped
	@$(FIGPY) $@
fig5: deps-figures sweep-micro
	@$(FIGPY) $@
fig6 fig7: deps-figures sweep-isotropic
	@$(FIGPY) $@
fig8 fig9: deps-figures sweep-uniaxial
	@$(FIGPY) $@

figures: deps-figures sweeps
	@for f in 1 2 3 4 5 6 7 8 9; do $(FIGPY) fig$$f || exit 1; done

figures-paper:
	@$(MAKE) --no-print-directory figures SET=paper
