# The replication planned in session 17 (model card "Session 17", Replication): the three arms of
# models/session17.mk (bigoracle, its like-for-like control bigvonly, the best vehicle-only recipe
# vonly-plain) from six NEW training starts, seeds 7-12 (each its own stage 1, cell stage and
# planner stages), evaluated on a fourth held-out set, data/s19-test, made here. The criterion was
# committed with this file, before any of these runs had finished. From the project root:
#   make -f models/session17-replication.mk -j2 -k    (B=DIR: where the seal-* binaries are; default build/bin)
# About 4.5 h of one core, 2.2-2.5 h of this 2-core VM (per seed, two jobs: stage 1 ~10 min,
# cell stage ~8.5, bigoracle ~8, bigvonly ~5, vonly-plain ~4.5; ~2.5 min per evaluation); make resumes where it stopped
# (a training that was interrupted restarts). It makes the training and validation folders it
# needs (data/s10-train, data/s12-val, data/s17-train) with the commands the model card lists, so a
# fresh checkout needs only the built binaries; where those folders already exist from an earlier
# run, `touch data/<name>/.made` keeps them. Never run it with -B. Before a session ends,
# `make -f models/session17-replication.mk save` copies the finished evaluations into
# models/results/s17r (commit them); the next session's `all` restores those and trains and
# evaluates only the rest.
B ?= build/bin
SEEDS := 7 8 9 10 11 12
EVAL_T19 = $(B)/seal-eval --data data/s19-test --threads 1 --quiet

out/s17r:
	mkdir -p $@
# The fourth held-out set: the data/s16-test commands with seal-gen seed 919 and weather seed 99.
data/s19-test/.made: | out/s17r
	$(B)/seal-gen --out data/s19-test --sequences 480 --frames-per-sequence 5 --seed 919 --resolution 640x360 --threads 1 --hidden-hazards 0.7 --hazard-twins --decisive-hazards --stats > out/s17r/gen-s19-test.log 2>&1
	$(B)/seal-weather --in data/s19-test --out data/s19-test --seed 99 --jobs 1 --score-width 160 --contact-rows 0 > out/s17r/weather-s19-test.log 2>&1
	touch $@

# The training and validation folders, as the model card made them (sessions 10, 12 and 16).
data/s10-train/.made: | out/s17r
	$(B)/seal-gen --out data/s10-train --sequences 1200 --frames-per-sequence 4 --seed 901 --resolution 640x360 --threads 2 --hidden-hazards 0.7 --hazard-twins --decisive-hazards --stats > out/s17r/gen-s10-train.log 2>&1
	$(B)/seal-weather --in data/s10-train --out data/s10-train --sequences $$(seq -f %04g 0 399) --seed 91 --jobs 2 --score-width 160 --contact-rows 0 > out/s17r/weather-s10-train.log 2>&1
	touch $@
data/s12-val/.made: | out/s17r
	$(B)/seal-gen --out data/s12-val --sequences 200 --frames-per-sequence 4 --seed 905 --resolution 640x360 --threads 1 --hidden-hazards 0.7 --hazard-twins --decisive-hazards --stats > out/s17r/gen-s12-val.log 2>&1
	$(B)/seal-weather --in data/s12-val --out data/s12-val --sequences $$(seq -f %04g 0 66) --seed 95 --jobs 1 --score-width 160 --contact-rows 0 > out/s17r/weather-s12-val.log 2>&1
	touch $@
data/s17-train/.made: | out/s17r
	$(B)/seal-gen --out data/s17-train --sequences 3600 --frames-per-sequence 4 --seed 917 --resolution 640x360 --threads 2 --hidden-hazards 0.7 --hazard-twins --decisive-hazards --stats > out/s17r/gen-s17-train.log 2>&1
	$(B)/seal-weather --in data/s17-train --out data/s17-train --sequences $$(seq -f %04g 0 1199) --seed 97 --jobs 2 --score-width 160 --contact-rows 0 > out/s17r/weather-s17-train.log 2>&1
	touch $@

# An evaluation a session committed (models/results/s17r: the seal-eval JSON and the gzipped
# per-frame CSV, `make ... save`) is restored from there, not re-run, and its model is not trained
# again: a replication longer than one session (each starts on a bare machine) goes on where the
# last one stopped. $(1) arm, $(2) seed, $(3) checkpoint, $(4) extra seal-eval flags.
RESULTS := models/results/s17r
define eval_rule
ifeq ($(wildcard $(RESULTS)/t19-$(1)-seed$(2).json),)
out/s17r/t19-$(1)-seed$(2).json: $(3) | data/s19-test/.made
	$(EVAL_T19) --checkpoint $$< --json $$@ --csv out/s17r/t19-$(1)-seed$(2).csv $(4) > $$@.log 2>&1
else
out/s17r/t19-$(1)-seed$(2).json: $(RESULTS)/t19-$(1)-seed$(2).json | out/s17r
	gunzip -c $(RESULTS)/t19-$(1)-seed$(2).csv.gz > out/s17r/t19-$(1)-seed$(2).csv
	cp $$< $$@
endif
endef

define seed_rules
runs/s11-warm-stage1-seed$(1)/teacher_noinfra_epoch004.pt: | out/s17r data/s10-train/.made
	$(B)/seal-train --config models/train-s11-warm-stage1-seed$(1).yaml --quiet > out/s17r/train-stage1-seed$(1).log 2>&1
runs/s11-warm-vonly-plain-seed$(1)/teacher_noinfra.pt: runs/s11-warm-stage1-seed$(1)/teacher_noinfra_epoch004.pt
	$(B)/seal-train --config models/train-s11-warm-vonly-plain-seed$(1).yaml --quiet > out/s17r/train-vonly-plain-seed$(1).log 2>&1
runs/s16-bigcells-seed$(1)/cells.pt: runs/s11-warm-stage1-seed$(1)/teacher_noinfra_epoch004.pt | data/s12-val/.made data/s17-train/.made
	$(B)/seal-train --config models/train-s16-bigcells-seed$(1).yaml --quiet > out/s17r/train-bigcells-seed$(1).log 2>&1
runs/s17-bigoracle-seed$(1)/teacher.pt: runs/s16-bigcells-seed$(1)/cells.pt | data/s12-val/.made
	$(B)/seal-train --config models/train-s17-bigoracle-seed$(1).yaml --quiet > out/s17r/train-bigoracle-seed$(1).log 2>&1
runs/s17-bigvonly-seed$(1)/teacher_noinfra.pt: runs/s16-bigcells-seed$(1)/cells.pt
	$(B)/seal-train --config models/train-s17-bigvonly-seed$(1).yaml --quiet > out/s17r/train-bigvonly-seed$(1).log 2>&1
$(call eval_rule,bigoracle,$(1),runs/s17-bigoracle-seed$(1)/teacher.pt,--hazard-maps-out out/s17r/maps-bigoracle-seed$(1).csv)
$(call eval_rule,bigvonly,$(1),runs/s17-bigvonly-seed$(1)/teacher_noinfra.pt,)
$(call eval_rule,vonly-plain,$(1),runs/s11-warm-vonly-plain-seed$(1)/teacher_noinfra.pt,)
endef
$(foreach s,$(SEEDS),$(eval $(call seed_rules,$(s))))

# `train` first (no test number can be seen before every model exists), then `all`.
# (`train` leaves out the models whose evaluation was committed.)
needed = $(if $(wildcard $(RESULTS)/t19-$(1)-seed$(2).json),,$(3))
train: $(foreach s,$(SEEDS),$(call needed,bigoracle,$(s),runs/s17-bigoracle-seed$(s)/teacher.pt) $(call needed,bigvonly,$(s),runs/s17-bigvonly-seed$(s)/teacher_noinfra.pt) $(call needed,vonly-plain,$(s),runs/s11-warm-vonly-plain-seed$(s)/teacher_noinfra.pt))
all: $(foreach s,$(SEEDS),out/s17r/t19-bigoracle-seed$(s).json out/s17r/t19-bigvonly-seed$(s).json out/s17r/t19-vonly-plain-seed$(s).json) | data/s19-test/.made
# Copies every finished evaluation into models/results/s17r (JSON, per-frame CSV gzipped), to commit.
save:
	mkdir -p $(RESULTS)
	for j in out/s17r/t19-*-seed*.json; do n=$$(basename $${j%.json}); test -s out/s17r/$$n.csv || continue; \
	  cp $$j $(RESULTS)/$$n.json; gzip -9nc out/s17r/$$n.csv > $(RESULTS)/$$n.csv.gz; done
# The comparisons of the criterion (model card "Session 17 / Replication"; run in session 19), and
# the secondary bigvonly vs vonly-plain: seal-compare --paired over seeds 7-12, text and JSON into
# out/s17r/compare-t19-*. Session 19's outputs are committed in models/results/s17r/.
empty :=
space := $(empty) $(empty)
comma := ,
arm_csvs = $(subst $(space),$(comma),$(strip $(foreach s,$(SEEDS),out/s17r/t19-$(1)-seed$(s).csv)))
COMPARE = $(B)/seal-compare --paired --data data/s19-test
compare: all
	$(COMPARE) --a bigoracle=$(call arm_csvs,bigoracle) --b bigvonly=$(call arm_csvs,bigvonly) --json out/s17r/compare-t19-bigoracle-bigvonly.json > out/s17r/compare-t19-bigoracle-bigvonly.txt
	$(COMPARE) --a bigoracle=$(call arm_csvs,bigoracle) --b vonly=$(call arm_csvs,vonly-plain) --json out/s17r/compare-t19-bigoracle-vonly.json > out/s17r/compare-t19-bigoracle-vonly.txt
	$(COMPARE) --a bigvonly=$(call arm_csvs,bigvonly) --b vonly=$(call arm_csvs,vonly-plain) --json out/s17r/compare-t19-bigvonly-vonly.json > out/s17r/compare-t19-bigvonly-vonly.txt
.PHONY: all train save compare
.DEFAULT_GOAL := all
