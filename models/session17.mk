# Session 17's runs (model card "Session 17"): the session-15 oracle-map planner (fcoracle) and its
# like-for-like vehicle-only control (fcvonly), both started from the cell stage trained on
# data/s10-train + data/s17-train (train-s16-bigcells*.yaml) instead of data/s10-train alone, seeds
# 1-6, evaluated with the best vehicle-only recipe (vonly-plain) on a third held-out set,
# data/s18-test, made here and not looked at before the criterion was committed. From the project root:
#   make -f models/session17.mk -j2 -k        (B=DIR: where the seal-* binaries are; default build/bin)
# Needs data/s10-train, data/s12-val, data/s17-train, runs/s11-warm-stage1* and
# runs/s11-warm-vonly-plain* of seeds 1-6 and runs/s16-bigcells{,-seed2} (models/README.md has their
# commands). Never run it with -B: it would retrain everything.
B ?= build/bin
SEEDS := 1 2 3 4 5 6
sfx = $(if $(filter 1,$(1)),,-seed$(1))
EVAL_T18 = $(B)/seal-eval --data data/s18-test --threads 1 --quiet

out/s17:
	mkdir -p $@
# The third held-out set: the data/s16-test commands with seal-gen seed 918 and weather seed 98.
data/s18-test/.made: | out/s17
	$(B)/seal-gen --out data/s18-test --sequences 480 --frames-per-sequence 5 --seed 918 --resolution 640x360 --threads 1 --hidden-hazards 0.7 --hazard-twins --decisive-hazards --stats > out/s17/gen-s18-test.log 2>&1
	$(B)/seal-weather --in data/s18-test --out data/s18-test --seed 98 --jobs 1 --score-width 160 --contact-rows 0 > out/s17/weather-s18-test.log 2>&1
	touch $@

define seed_rules
runs/s16-bigcells$(call sfx,$(1))/cells.pt: runs/s11-warm-stage1$(call sfx,$(1))/teacher_noinfra_epoch004.pt | out/s17
	$(B)/seal-train --config models/train-s16-bigcells$(call sfx,$(1)).yaml --quiet > out/s17/train-bigcells-seed$(1).log 2>&1
runs/s17-bigoracle$(call sfx,$(1))/teacher.pt: runs/s16-bigcells$(call sfx,$(1))/cells.pt
	$(B)/seal-train --config models/train-s17-bigoracle$(call sfx,$(1)).yaml --quiet > out/s17/train-bigoracle-seed$(1).log 2>&1
runs/s17-bigvonly$(call sfx,$(1))/teacher_noinfra.pt: runs/s16-bigcells$(call sfx,$(1))/cells.pt
	$(B)/seal-train --config models/train-s17-bigvonly$(call sfx,$(1)).yaml --quiet > out/s17/train-bigvonly-seed$(1).log 2>&1
out/s17/t18-bigoracle-seed$(1).json: runs/s17-bigoracle$(call sfx,$(1))/teacher.pt | data/s18-test/.made
	$(EVAL_T18) --checkpoint $$< --json $$@ --csv out/s17/t18-bigoracle-seed$(1).csv --hazard-maps-out out/s17/maps-bigoracle-seed$(1).csv > $$@.log 2>&1
out/s17/t18-bigvonly-seed$(1).json: runs/s17-bigvonly$(call sfx,$(1))/teacher_noinfra.pt | data/s18-test/.made
	$(EVAL_T18) --checkpoint $$< --json $$@ --csv out/s17/t18-bigvonly-seed$(1).csv > $$@.log 2>&1
out/s17/t18-vonly-plain-seed$(1).json: runs/s11-warm-vonly-plain$(call sfx,$(1))/teacher_noinfra.pt | data/s18-test/.made
	$(EVAL_T18) --checkpoint $$< --json $$@ --csv out/s17/t18-vonly-plain-seed$(1).csv > $$@.log 2>&1
endef
$(foreach s,$(SEEDS),$(eval $(call seed_rules,$(s))))

# The held-out set first, beside the first training; then seed by seed, so that the evaluations
# run as their checkpoints appear.
train: $(foreach s,$(SEEDS),runs/s17-bigoracle$(call sfx,$(s))/teacher.pt runs/s17-bigvonly$(call sfx,$(s))/teacher_noinfra.pt)
all: data/s18-test/.made
all: $(foreach s,$(SEEDS),out/s17/t18-bigoracle-seed$(s).json out/s17/t18-bigvonly-seed$(s).json out/s17/t18-vonly-plain-seed$(s).json)
# Secondary (declared with the plan, run after `all`): session 15's fcoracle, the same planner on the
# cell stage of data/s10-train alone, seeds 1-6 on data/s18-test: does the better head help it?
define fc_rules
out/s17/t18-fcoracle-seed$(1).json: runs/s15-fcoracle$(call sfx,$(1))/teacher.pt | data/s18-test/.made
	$(EVAL_T18) --checkpoint $$< --json $$@ --csv out/s17/t18-fcoracle-seed$(1).csv > $$@.log 2>&1
endef
$(foreach s,$(SEEDS),$(eval $(call fc_rules,$(s))))
fc: $(foreach s,$(SEEDS),out/s17/t18-fcoracle-seed$(s).json)
.PHONY: all train fc
.DEFAULT_GOAL := all
