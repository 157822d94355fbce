# Process-level contract tests: exit codes, one-line error messages naming file and line (or JSON
# path), no partial output, options that change the output. Label "cli".
set(RUN ${CMAKE_CURRENT_SOURCE_DIR}/run_case.sh ${CMAKE_BINARY_DIR}/test-tmp/cli)
set(FIX ${CMAKE_SOURCE_DIR}/data-fixtures)
set(SYNTH $<TARGET_FILE:mfgp-synth>)
set(TRAIN $<TARGET_FILE:mfgp-train>)
set(PREDICT $<TARGET_FILE:mfgp-predict>)

# Label "cli", and "cmu" when the command reads the CMU clips (a paper clip list, an SS/SS_TT path, or
# one of the lists here that name CMU clips).
function(mfgp_cli_test name rc regex absent)
  add_test(NAME cli/${name} COMMAND bash ${RUN} ${name} ${rc} ${regex} ${absent} -- ${ARGN})
  set(labels "cli")
  string(REGEX MATCH "configs/paper-|[0-9][0-9]/[0-9][0-9]|nolabel-list|predict-list|bad-style-report" reads_cmu "${ARGN}")
  if(reads_cmu)
    list(APPEND labels "cmu")
  endif()
  set_tests_properties(cli/${name} PROPERTIES LABELS "${labels}")
endfunction()

# Each malformed skeleton: exit 2, one line naming file:line, no BVH written.
foreach(case IN ITEMS "empty.asf:1" "truncated.asf:33" "binary.asf:1" "duplicate_bone.asf:37"
                      "hierarchy_cycle.asf:48" "unknown_parent.asf:48" "missing_section.asf:43"
                      "unknown_dof.asf:30" "nonnumeric.asf:39")
  string(REPLACE ":" ";" parts ${case})
  list(GET parts 0 file)
  list(GET parts 1 line)
  mfgp_cli_test(bad-${file} 2 "mfgp-synth: parse error: .*bad/${file}:${line}" out.bvh
                ${SYNTH} convert --asf ${FIX}/bad/${file} --amc ${FIX}/tiny.amc -o @TMP@/out.bvh)
endforeach()
# Each malformed motion.
foreach(case IN ITEMS "empty.amc:1" "truncated.amc:14" "binary.amc:1" "unknown_bone.amc:10"
                      "wrong_count.amc:6" "nonnumeric.amc:14" "nan.amc:7" "inf.amc:13"
                      "missing_bone.amc:11" "duplicate_bone.amc:11")
  string(REPLACE ":" ";" parts ${case})
  list(GET parts 0 file)
  list(GET parts 1 line)
  mfgp_cli_test(bad-${file} 2 "mfgp-synth: parse error: .*bad/${file}:${line}" out.bvh
                ${SYNTH} convert --asf ${FIX}/tiny.asf --amc ${FIX}/bad/${file} -o @TMP@/out.bvh)
endforeach()
# A failed conversion never replaces a good file.
mfgp_cli_test(bad-input-keeps-good-file 2 "truncated.amc:14" keep:out.bvh
              ${SYNTH} convert --asf ${FIX}/tiny.asf --amc ${FIX}/bad/truncated.amc -o @TMP@/out.bvh)

# Clip lists.
mfgp_cli_test(cliplist-missing-key 2 "config error: .*cliplist_missing_key.json: clips\\[0\\]\\.asf: missing key" out.csv
              ${SYNTH} features --clips ${FIX}/bad/cliplist_missing_key.json --data ${FIX} -o @TMP@/out.csv)
mfgp_cli_test(cliplist-unknown-key 2 "clips\\[0\\]\\.gaitt: unknown key" out.csv
              ${SYNTH} features --clips ${FIX}/bad/cliplist_unknown_key.json --data ${FIX} -o @TMP@/out.csv)
mfgp_cli_test(cliplist-bad-json 2 "parse error: .*cliplist_bad_json.json: invalid JSON" out.csv
              ${SYNTH} features --clips ${FIX}/bad/cliplist_bad_json.json --data ${FIX} -o @TMP@/out.csv)
mfgp_cli_test(cliplist-bad-type 2 "downsample: expected an integer" out.csv
              ${SYNTH} features --clips ${FIX}/bad/cliplist_bad_type.json --data ${FIX} -o @TMP@/out.csv)
mfgp_cli_test(cliplist-missing-file-train 2 "clips\\[1\\]: clip no_such_clip: file not found: .*no_such_clip.amc" model.json
              ${TRAIN} --config ${CMAKE_SOURCE_DIR}/configs/cdm-style.json --clips ${FIX}/bad/cliplist_missing_file.json --data ${FIX} -o @TMP@/model.json)
mfgp_cli_test(features-skips-missing-clip 0 "clip 07_12 .* skipped" -
              ${SYNTH} features --clips ${CMAKE_SOURCE_DIR}/configs/paper-test.json -o @TMP@/out.csv)
mfgp_cli_test(features-of-tiny-skeleton 2 "model error: .*lowerback" out.csv
              ${SYNTH} features --clips ${CMAKE_CURRENT_SOURCE_DIR}/tiny-list.json --data ${FIX} -o @TMP@/out.csv)

# Data folder, usage, i/o.
mfgp_cli_test(no-data-folder 2 "CMU data folder not found .*--data .*MFGP_DATA.*mocap.cs.cmu.edu" model.json
              ${TRAIN} --config ${CMAKE_SOURCE_DIR}/configs/cdm-style.json --clips ${CMAKE_SOURCE_DIR}/configs/paper-train.json --data /nonexistent/cmu -o @TMP@/model.json)
mfgp_cli_test(usage-no-subcommand 1 "usage error" - ${SYNTH})
mfgp_cli_test(usage-missing-option 1 "usage error: .*--amc" out.bvh ${SYNTH} convert --asf ${FIX}/tiny.asf -o @TMP@/out.bvh)
mfgp_cli_test(usage-bad-order 1 "usage error: .*rotation-order" out.bvh
              ${SYNTH} convert --asf ${FIX}/tiny.asf --amc ${FIX}/tiny.amc --rotation-order ABC -o @TMP@/out.bvh)
mfgp_cli_test(predict-no-subcommand 1 "usage error" - ${PREDICT})
mfgp_cli_test(unwritable-output 4 "i/o error: .*/no/such/dir/out.bvh" -
              ${SYNTH} convert --asf ${FIX}/tiny.asf --amc ${FIX}/tiny.amc -o @TMP@/no/such/dir/out.bvh)
mfgp_cli_test(help-describes-convert 0 "--via-features" - ${SYNTH} convert --help)
mfgp_cli_test(version 0 "mfgp [0-9]+\\.[0-9]+" - ${TRAIN} --version)

# Output contracts: the tiny fixture's BVH equals the golden file; options change the output.
add_test(NAME cli/convert-golden COMMAND bash -c
  "${SYNTH} convert --asf ${FIX}/tiny.asf --amc ${FIX}/tiny.amc -o $0/golden.bvh --log-level warn && cmp $0/golden.bvh ${FIX}/golden/tiny.bvh && \
   ${SYNTH} convert --asf ${FIX}/tiny.asf --amc ${FIX}/tiny.amc -o $0/xyz.bvh --rotation-order XYZ --log-level warn && ! cmp -s $0/xyz.bvh $0/golden.bvh && grep -q 'Xrotation Yrotation Zrotation' $0/xyz.bvh && \
   ${SYNTH} convert --asf ${FIX}/tiny.asf --amc ${FIX}/tiny.amc -o $0/tiny.amc --log-level warn && grep -q ':DEGREES' $0/tiny.amc && \
   ${SYNTH} convert --asf ${FIX}/tiny.asf --amc ${FIX}/tiny.amc -o $0/ds.bvh --downsample 2 --log-level warn && grep -q 'Frames: 2' $0/ds.bvh"
  ${CMAKE_BINARY_DIR}/test-tmp)
set_tests_properties(cli/convert-golden PROPERTIES LABELS "cli")

# mfgp-train: the five paper variants on the real training clips with a small iteration cap write
# loadable models and lower the objective (tests/cli/train_variant.sh checks both).
foreach(variant IN ITEMS gpdm gpdm-style bgpdm bgpdm-style cdm-style)
  add_test(NAME cli/train-${variant} COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/train_variant.sh ${TRAIN}
           ${CMAKE_SOURCE_DIR}/configs/${variant}.json ${CMAKE_SOURCE_DIR}/configs/paper-train.json
           ${CMAKE_BINARY_DIR}/test-tmp/cli/train-${variant} $<TARGET_FILE:mfgp-test-model>)
  set_tests_properties(cli/train-${variant} PROPERTIES LABELS "cli;cmu" TIMEOUT 300)
endforeach()
# Bad configurations name their key; nothing is written.
mfgp_cli_test(config-unknown-label 2 "config error: .*bad-config-label.json: factors\\[1\\]\\.tie: clip 02_02 has no label 'speed'" model.json
              ${TRAIN} --config ${CMAKE_CURRENT_SOURCE_DIR}/bad-config-label.json --clips ${CMAKE_SOURCE_DIR}/configs/paper-train.json -o @TMP@/model.json)
mfgp_cli_test(config-zero-dim 2 "config error: .*bad-config-dim.json: factors\\[0\\]\\.dim: must be 1..100, got 0" model.json
              ${TRAIN} --config ${CMAKE_CURRENT_SOURCE_DIR}/bad-config-dim.json --clips ${CMAKE_SOURCE_DIR}/configs/paper-train.json -o @TMP@/model.json)
mfgp_cli_test(config-label-missing-in-list 2 "config error: .*cdm-style.json: factors\\[0\\]\\.tie: clip tiny has no label 'subject'" model.json
              ${TRAIN} --config ${CMAKE_SOURCE_DIR}/configs/cdm-style.json --clips ${CMAKE_CURRENT_SOURCE_DIR}/nolabel-list.json -o @TMP@/model.json)
mfgp_cli_test(train-no-clips 1 "mfgp-train: usage error: --clips: required \\(unless --dump-config\\)" model.json
              ${TRAIN} --config ${CMAKE_SOURCE_DIR}/configs/cdm-style.json -o @TMP@/model.json)
mfgp_cli_test(train-no-output 1 "mfgp-train: usage error: --output: required \\(unless --dump-config\\)" model.json
              ${TRAIN} --config ${CMAKE_SOURCE_DIR}/configs/cdm-style.json --clips ${CMAKE_CURRENT_SOURCE_DIR}/tiny-list.json)
mfgp_cli_test(train-keeps-good-model 2 "factors\\[0\\]\\.dim" keep:model.json
              ${TRAIN} --config ${CMAKE_CURRENT_SOURCE_DIR}/bad-config-dim.json --clips ${CMAKE_SOURCE_DIR}/configs/paper-train.json -o @TMP@/model.json)

# --dump-config: every default written out, the options applied, and the output loads back as the same configuration.
add_test(NAME cli/train-dump-config
         COMMAND bash -c "set -e; mkdir -p \"$2\"; \"$0\" --config \"$1\" --max-iterations 77 --dump-config > \"$2/d.json\"; grep -q '\"max_iterations\": 77' \"$2/d.json\"; grep -q '\"parameter_tolerance\": 1e-10' \"$2/d.json\"; \"$0\" --config \"$2/d.json\" --dump-config | cmp - \"$2/d.json\"; echo passed"
                 ${TRAIN} ${CMAKE_SOURCE_DIR}/configs/cdm-style.json ${CMAKE_BINARY_DIR}/test-tmp/cli/dump-config)
set_tests_properties(cli/train-dump-config PROPERTIES LABELS "cli" PASS_REGULAR_EXPRESSION "passed")
add_test(NAME cli/train-name
         COMMAND bash -c "\"$0\" --config \"$1\" --name cdm-48 --dump-config | grep -q '\"name\": \"cdm-48\"' && echo passed"
                 ${TRAIN} ${CMAKE_SOURCE_DIR}/configs/cdm-style.json)
set_tests_properties(cli/train-name PROPERTIES LABELS "cli" PASS_REGULAR_EXPRESSION "passed")
add_test(NAME cli/train-name-empty  # CMake drops an empty argument, bash passes it
         COMMAND bash -c "\"$0\" --config \"$1\" --name '' --dump-config 2>&1; test $? = 1 && echo exit-1"
                 ${TRAIN} ${CMAKE_SOURCE_DIR}/configs/cdm-style.json)
set_tests_properties(cli/train-name-empty PROPERTIES LABELS "cli"
                     PASS_REGULAR_EXPRESSION "mfgp-train: usage error: --name: must not be empty\nexit-1")

# mfgp-predict end to end on real clips, and its error messages.
add_test(NAME cli/predict-e2e COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/predict_e2e.sh ${TRAIN} ${PREDICT}
         ${CMAKE_SOURCE_DIR} ${CMAKE_BINARY_DIR}/test-tmp/cli/predict-e2e)
set_tests_properties(cli/predict-e2e PROPERTIES LABELS "cli;cmu" TIMEOUT 600 COST 20)
add_test(NAME cli/sparse-e2e COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/sparse_e2e.sh ${TRAIN} ${PREDICT} ${SYNTH}
         ${CMAKE_SOURCE_DIR} ${CMAKE_BINARY_DIR}/test-tmp/cli/sparse-e2e)
# COST: the longest tests start first, so that two jobs finish together (a fresh clone has no
# timings for ctest to schedule by; under the sanitizers these two take 40-50 s each).
set_tests_properties(cli/sparse-e2e PROPERTIES LABELS "cli;cmu" TIMEOUT 600 COST 100)
mfgp_cli_test(predict-other-layout 2 "model error: the clip has 89 feature dimensions, the model 4" pred.csv
              ${PREDICT} clip --model ${FIX}/models/model_v1_cdm.json --asf 07/07.asf --amc 07/07_02.amc -o @TMP@/pred.csv)
set(CDM_MODEL ${CMAKE_BINARY_DIR}/test-tmp/cli/train-cdm-style/model.json)  # from cli/train-cdm-style
mfgp_cli_test(predict-unknown-label 2 "model error: factor 'subject' has no learned value 'zz' \\(learned: 02, 35, 08\\)" pred.csv
              ${PREDICT} clip --model ${CDM_MODEL} --asf 07/07.asf --amc 07/07_02.amc --fix subject=zz -o @TMP@/pred.csv)
mfgp_cli_test(predict-bad-fix 1 "usage error: --fix: expected FACTOR=VALUE" pred.csv
              ${PREDICT} clip --model ${CDM_MODEL} --asf 07/07.asf --amc 07/07_02.amc --fix subject -o @TMP@/pred.csv)
mfgp_cli_test(predict-bad-condition 1 "usage error: --condition: both not in {given,training}" pred.csv
              ${PREDICT} clip --model ${CDM_MODEL} --asf 07/07.asf --amc 07/07_02.amc --condition both -o @TMP@/pred.csv)
mfgp_cli_test(predict-bad-future 1 "usage error: --gpdm-future: sampled not in {sample,mean,dynamics,joint,moments}" pred.csv
              ${PREDICT} clip --model ${CDM_MODEL} --asf 07/07.asf --amc 07/07_02.amc --gpdm-future sampled -o @TMP@/pred.csv)
mfgp_cli_test(predict-bad-evidence 1 "usage error: --sample-evidence: must be a finite number >= 0, got -0.5" pred.csv
              ${PREDICT} clip --model ${CDM_MODEL} --asf 07/07.asf --amc 07/07_02.amc --sample-evidence -0.5 -o @TMP@/pred.csv)
set_tests_properties(cli/train-cdm-style PROPERTIES FIXTURES_SETUP cdm_model)
mfgp_cli_test(predict-bad-unit 1 "usage error: --unit: expected 1..1 or a model file" table.json
              ${PREDICT} table --models ${CDM_MODEL} --clips ${CMAKE_CURRENT_SOURCE_DIR}/predict-list.json --unit 3 -o @TMP@)
mfgp_cli_test(predict-scale-one-clip 1 "usage error: --fit-variance-scale: needs at least 2 clips present" table.json
              ${PREDICT} table --models ${CDM_MODEL} --clips ${CMAKE_CURRENT_SOURCE_DIR}/tiny-list.json --data ${FIX}
              --fit-variance-scale @TMP@/scaled -o @TMP@)
mfgp_cli_test(predict-bad-plot-feature 1 "usage error: --plot-features: no feature 'knee'" pred.csv
              ${PREDICT} clip --model ${CDM_MODEL} --asf 07/07.asf --amc 07/07_02.amc --max-iterations 2 --starts 1
              --plot @TMP@/p.svg --plot-features knee -o @TMP@/pred.csv)
set_tests_properties(cli/predict-unknown-label cli/predict-bad-fix cli/predict-bad-condition cli/predict-bad-future
                     cli/predict-bad-unit cli/predict-bad-plot-feature cli/predict-scale-one-clip
                     PROPERTIES FIXTURES_REQUIRED cdm_model)
mfgp_cli_test(predict-bad-model-file 2 "parse error: .*cliplist_bad_json.json: invalid JSON" pred.csv
              ${PREDICT} clip --model ${FIX}/bad/cliplist_bad_json.json --asf 07/07.asf --amc 07/07_02.amc -o @TMP@/pred.csv)
add_test(NAME cli/train-interrupted COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/interrupt_train.sh ${TRAIN}
         ${CMAKE_SOURCE_DIR} ${CMAKE_BINARY_DIR}/test-tmp/cli/train-interrupted $<TARGET_FILE:mfgp-test-model>)
set_tests_properties(cli/train-interrupted PROPERTIES LABELS "cli;cmu" TIMEOUT 120)

# mfgp-synth generate end to end on models trained on the real clips (tests/cli/synth_e2e.sh).
# MFGP_E2E_ITERATIONS > 0 (the sanitizer pass): train the end-to-end models for at most that many
# iterations and check only the contracts there.
set(MFGP_E2E_ITERATIONS 0 CACHE STRING "Iteration cap of the end-to-end synthesis test's training (0: as configured)")
add_test(NAME cli/synth-e2e COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/synth_e2e.sh ${TRAIN} ${SYNTH}
         ${CMAKE_SOURCE_DIR} ${CMAKE_BINARY_DIR}/test-tmp/cli/synth-e2e ${MFGP_E2E_ITERATIONS})
set_tests_properties(cli/synth-e2e PROPERTIES LABELS "cli;cmu" TIMEOUT 900 FIXTURES_SETUP synth_models COST 100)
set(SYNTH_CDM ${CMAKE_BINARY_DIR}/test-tmp/cli/synth-e2e/cdm.json)
mfgp_cli_test(synth-unknown-subject 2 "model error: factor 'subject' has no learned value '99' \\(learned: 02, 35, 08\\)" out.bvh
              ${SYNTH} generate --model ${SYNTH_CDM} --subject 99 --gait walk --frames 10 -o @TMP@/out.bvh)
mfgp_cli_test(synth-bad-hull-blend 1 "usage error: --hull-blend: some not in {modes,all}" out.bvh
              ${SYNTH} generate --model ${SYNTH_CDM} --sample-subject --sample-gait --frames 20 --hull-blend some -o @TMP@/out.bvh)
mfgp_cli_test(synth-bad-transition 1 "usage error: --transition: expected FROM:TO:START:END \\(e.g. walk:run:40:80\\), got 'walk:run:40'" out.bvh
              ${SYNTH} generate --model ${SYNTH_CDM} --subject 02 --transition walk:run:40 --frames 10 -o @TMP@/out.bvh)
mfgp_cli_test(synth-transition-order 1 "usage error: --transition: a transition needs 0 <= START < END, got 50:40" out.bvh
              ${SYNTH} generate --model ${SYNTH_CDM} --subject 02 --transition walk:run:50:40 --frames 10 -o @TMP@/out.bvh)
mfgp_cli_test(synth-no-gait 1 "usage error: choose a value for the model's style factor 'gait' \\(--gait or --sample-gait\\)" out.bvh
              ${SYNTH} generate --model ${SYNTH_CDM} --subject 02 --frames 10 -o @TMP@/out.bvh)
mfgp_cli_test(synth-style-syntax 1 "usage error: --style: expected NAME=VALUE \\(e.g. trial=mean\\), got 'trial'" out.bvh
              ${SYNTH} generate --model ${SYNTH_CDM} --subject 02 --gait walk --style trial --frames 10 -o @TMP@/out.bvh)
mfgp_cli_test(synth-style-twice 1 "usage error: --gait: factor 'gait' is also given by --style" out.bvh
              ${SYNTH} generate --model ${SYNTH_CDM} --subject 02 --gait walk --style gait=run --frames 10 -o @TMP@/out.bvh)
mfgp_cli_test(synth-style-repeated 1 "usage error: --style: factor 'trial' given twice" out.bvh
              ${SYNTH} generate --model ${SYNTH_CDM} --subject 02 --gait walk --style trial=mean --style trial=mean --frames 10 -o @TMP@/out.bvh)
mfgp_cli_test(synth-style-unknown 1 "usage error: the model has no style factor 'trial' \\(style factors: subject, gait\\)" out.bvh
              ${SYNTH} generate --model ${SYNTH_CDM} --subject 02 --gait walk --style trial=mean --frames 10 -o @TMP@/out.bvh)
mfgp_cli_test(synth-style-value 2 "model error: factor 'gait' has no learned value 'jog'" out.bvh
              ${SYNTH} generate --model ${SYNTH_CDM} --subject 02 --style gait=jog --frames 10 -o @TMP@/out.bvh)
mfgp_cli_test(synth-exclusive 1 "usage error: .*--subject excludes --sample-subject" out.bvh
              ${SYNTH} generate --model ${SYNTH_CDM} --subject 02 --sample-subject --gait walk --frames 10 -o @TMP@/out.bvh)
mfgp_cli_test(synth-not-pose-model 2 "model error: the model has 4 output dimensions. decoding a motion needs the 89-D pose feature" out.bvh
              ${SYNTH} generate --model ${FIX}/models/model_v1_cdm.json --subject a --gait walk --frames 10 --asf 02/02.asf -o @TMP@/out.bvh)
mfgp_cli_test(synth-keeps-good-file 2 "no learned value" keep:out.bvh
              ${SYNTH} generate --model ${SYNTH_CDM} --subject 99 --gait walk --frames 10 -o @TMP@/out.bvh)
mfgp_cli_test(synth-latent-bad-style 2 "model error: .*bad-style-report.json: styles.gait: needs \"first\": a list of 3 numbers" latent.svg
              ${SYNTH} latent --model ${SYNTH_CDM} --styles ${CMAKE_CURRENT_SOURCE_DIR}/bad-style-report.json -o @TMP@/latent.svg)
mfgp_cli_test(synth-negative-dtheta 1 "usage error: --dtheta: the step size must be positive" out.bvh
              ${SYNTH} generate --model ${SYNTH_CDM} --subject 02 --gait walk --dtheta -0.2 --frames 10 -o @TMP@/out.bvh)
set_tests_properties(cli/synth-latent-bad-style cli/synth-negative-dtheta PROPERTIES FIXTURES_REQUIRED synth_models)
set_tests_properties(cli/synth-unknown-subject cli/synth-bad-hull-blend cli/synth-bad-transition cli/synth-transition-order cli/synth-no-gait
                     cli/synth-exclusive cli/synth-keeps-good-file cli/synth-style-syntax cli/synth-style-twice
                     cli/synth-style-repeated cli/synth-style-unknown cli/synth-style-value
                     PROPERTIES FIXTURES_REQUIRED synth_models)

# Tests on models trained from the CMU clips need the data folder too.
foreach(fixture IN ITEMS cdm_model synth_models)
  get_property(all_tests DIRECTORY PROPERTY TESTS)
  foreach(t IN LISTS all_tests)
    get_test_property(${t} FIXTURES_REQUIRED required)
    if(required AND "${fixture}" IN_LIST required)
      set_property(TEST ${t} APPEND PROPERTY LABELS "cmu")
    endif()
  endforeach()
endforeach()

# File-system faults and hostile paths (tests/cli/faults): a full disk (an LD_PRELOAD write() that
# fails with ENOSPC for temporary files), /dev/full, a FIFO and a directory as outputs, an
# unwritable folder, a symbolic link, /dev/zero and a FIFO as inputs, a 100000-deep JSON file.
add_library(mfgp_enospc_shim MODULE faults/enospc_shim.c)
set_target_properties(mfgp_enospc_shim PROPERTIES PREFIX "" LINKER_LANGUAGE C)
target_link_libraries(mfgp_enospc_shim PRIVATE dl)
add_test(NAME cli/fs-faults COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/faults/fs_faults.sh ${SYNTH}
         $<TARGET_FILE:mfgp_enospc_shim> ${FIX} ${CMAKE_BINARY_DIR}/test-tmp/cli/fs-faults)
set_tests_properties(cli/fs-faults PROPERTIES LABELS "cli" TIMEOUT 120)

# Hostile input (issue 13's findings), each pinned: JSON numbers that overflow, duplicate keys,
# values range-checked at load, NaN options, options that do not apply, the frame limit, one-line
# usage errors, a 2 MB key shortened in the message, a clip too short after downsampling.
mfgp_cli_test(cliplist-overflow 2 "config error: .*cliplist_overflow.json: clips\\[0\\]\\.first: number out of range" out.csv
              ${SYNTH} features --clips ${FIX}/bad/cliplist_overflow.json --data ${FIX} -o @TMP@/out.csv)
mfgp_cli_test(cliplist-duplicate-key 2 "config error: .*cliplist_duplicate_key.json: clips\\[0\\]\\.last: duplicate key" out.csv
              ${SYNTH} features --clips ${FIX}/bad/cliplist_duplicate_key.json --data ${FIX} -o @TMP@/out.csv)
mfgp_cli_test(cliplist-one-frame 2 "config error: .*cliplist_one_frame.json: clips\\[0\\]: clip tiny has 1 frame\\(s\\) after downsampling by 4" model.json
              ${TRAIN} --config ${CMAKE_SOURCE_DIR}/configs/cdm-style.json --clips ${FIX}/bad/cliplist_one_frame.json --data ${FIX} -o @TMP@/model.json)
mfgp_cli_test(config-overflow 2 "config error: .*config_overflow.json: noise\\.beta: number out of range" model.json
              ${TRAIN} --config ${FIX}/bad/config_overflow.json --clips ${CMAKE_CURRENT_SOURCE_DIR}/tiny-list.json --data ${FIX} -o @TMP@/model.json)
mfgp_cli_test(config-duplicate-key 2 "config error: .*config_duplicate_key.json: std_floor: duplicate key" model.json
              ${TRAIN} --config ${FIX}/bad/config_duplicate_key.json --clips ${CMAKE_CURRENT_SOURCE_DIR}/tiny-list.json --data ${FIX} -o @TMP@/model.json)
mfgp_cli_test(config-gradient-tolerance 2 "^mfgp-train: config error: .*config_gradient_tolerance.json: train\\.gradient_tolerance: must be in 0\\.\\.1e\\+06, got -1$" model.json
              ${TRAIN} --config ${FIX}/bad/config_gradient_tolerance.json --clips ${CMAKE_CURRENT_SOURCE_DIR}/tiny-list.json --data ${FIX} -o @TMP@/model.json)
mfgp_cli_test(config-init-noise 2 "config error: .*config_init_noise.json: init\\.noise: must be in 0\\.\\.10, got 1e\\+308" model.json
              ${TRAIN} --config ${FIX}/bad/config_init_noise.json --clips ${CMAKE_CURRENT_SOURCE_DIR}/tiny-list.json --data ${FIX} -o @TMP@/model.json)
mfgp_cli_test(model-overflow 2 "model error: .*model_overflow.json: normalisation\\.std\\[1\\]: number out of range" out.svg
              ${SYNTH} latent --model ${FIX}/bad/model_overflow.json -o @TMP@/out.svg)
string(REPEAT "k" 2000000 long_key)
file(WRITE ${CMAKE_CURRENT_BINARY_DIR}/long-key-list.json "{\"downsample\": 1, \"${long_key}\": 1, \"clips\": []}")
mfgp_cli_test(long-key-shortened 2 "^mfgp-synth: config error: .{0,300}: kkkk.{0,80}\\.\\.\\.: unknown key$" out.csv
              ${SYNTH} features --clips ${CMAKE_CURRENT_BINARY_DIR}/long-key-list.json --data ${FIX} -o @TMP@/out.csv)
mfgp_cli_test(usage-one-line 1 "^mfgp-synth: usage error: .*--no-such-option.* \\(see mfgp-synth --help\\)$" -
              ${SYNTH} convert --asf a.asf --amc a.amc -o @TMP@/a.bvh --no-such-option)
mfgp_cli_test(synth-fps-nan 1 "usage error: --fps: must be a finite number, got 'nan'" out.bvh
              ${SYNTH} generate --model ${CDM_MODEL} --subject 02 --gait walk --frames 10 --fps nan -o @TMP@/out.bvh)
mfgp_cli_test(synth-dtheta-nan 1 "usage error: --dtheta: must be a finite number, got 'nan'" out.bvh
              ${SYNTH} generate --model ${CDM_MODEL} --subject 02 --gait walk --frames 10 --dtheta nan -o @TMP@/out.bvh)
mfgp_cli_test(synth-start-clip-cdm 1 "usage error: --start-clip: only for GPDM models" out.bvh
              ${SYNTH} generate --model ${CDM_MODEL} --subject 02 --gait walk --frames 10 --start-clip bogus -o @TMP@/out.bvh)
mfgp_cli_test(synth-frames-limit 1 "usage error: --frames: Value 1000000 not in range 2 to 100000" out.bvh
              ${SYNTH} generate --model ${CDM_MODEL} --subject 02 --gait walk --frames 1000000 -o @TMP@/out.bvh)
# Several outputs of one command are replaced together or not at all.
mfgp_cli_test(synth-outputs-atomic 4 "i/o error: .*: is a directory, not a regular file: not replaced" keep:g.bvh
              ${SYNTH} generate --model ${CDM_MODEL} --subject 02 --gait walk --frames 10 -o @TMP@/g.bvh --sheet @TMP@ --no-reference)
mfgp_cli_test(synth-outputs-atomic-amc 4 "i/o error: /nonexistent/x.amc: cannot create a temporary file" h.bvh
              ${SYNTH} generate --model ${CDM_MODEL} --subject 02 --gait walk --frames 10 -o @TMP@/h.bvh --amc /nonexistent/x.amc --no-reference)
mfgp_cli_test(synth-report-dev-full 4 "i/o error: /dev/full: is a character device, not a regular file: not replaced" r.bvh
              ${SYNTH} generate --model ${CDM_MODEL} --subject 02 --gait walk --frames 10 -o @TMP@/r.bvh --report /dev/full --no-reference)
set_tests_properties(cli/synth-fps-nan cli/synth-dtheta-nan cli/synth-start-clip-cdm cli/synth-frames-limit cli/synth-outputs-atomic
                     cli/synth-outputs-atomic-amc cli/synth-report-dev-full PROPERTIES FIXTURES_REQUIRED cdm_model LABELS "cli;cmu")

# mfgp-synth view: a BVH the page could not parse is refused (exit 2, file:line), before any page
# is written; a good page already there is kept; labels and reports must fit the motions.
foreach(case IN ITEMS "empty.bvh:1" "truncated.bvh:29" "wrong_count.bvh:29" "nonnumeric.bvh:30"
                      "unknown_channel.bvh:9" "missing_brace.bvh:7" "duplicate_joint.bvh:14" "no_motion.bvh:25")
  string(REPLACE ":" ";" parts ${case})
  list(GET parts 0 file)
  list(GET parts 1 line)
  mfgp_cli_test(view-bad-${file} 2 "mfgp-synth: parse error: .*bad/${file}:${line}" page.html
                ${SYNTH} view ${FIX}/golden/tiny.bvh ${FIX}/bad/${file} -o @TMP@/page.html)
endforeach()
mfgp_cli_test(view-bad-keeps-good-page 2 "truncated.bvh:29" keep:page.html
              ${SYNTH} view ${FIX}/bad/truncated.bvh -o @TMP@/page.html)
mfgp_cli_test(view-labels-count 1 "usage error: --labels: 1 labels for 2 BVH files" page.html
              ${SYNTH} view ${FIX}/golden/tiny.bvh ${FIX}/golden/tiny.bvh --labels one -o @TMP@/page.html)
mfgp_cli_test(view-report-no-bvh 1 "usage error: .*bad-style-report.json: no BVH named bad-style-report.bvh" page.html
              ${SYNTH} view ${FIX}/golden/tiny.bvh --report ${CMAKE_CURRENT_SOURCE_DIR}/bad-style-report.json -o @TMP@/page.html)
mfgp_cli_test(view-tiny 0 "wrote .*page.html \\(2 motions, 0 reports" -
              ${SYNTH} view ${FIX}/golden/tiny.bvh ${FIX}/golden/tiny.bvh --labels "a,b" --title "x<y" -o @TMP@/page.html)
