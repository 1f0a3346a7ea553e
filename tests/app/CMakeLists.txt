# Tests of the two executables, run the way a user runs them.
add_test(NAME app.cli_version COMMAND reachlab-cli --version)
set_tests_properties(app.cli_version PROPERTIES LABELS app PASS_REGULAR_EXPRESSION "reachlab-cli [0-9]+\\.[0-9]+")
add_test(NAME app.cli_help_lists_commands COMMAND reachlab-cli --help)
set_tests_properties(app.cli_help_lists_commands PROPERTIES LABELS app PASS_REGULAR_EXPRESSION "skeleton")
# An unknown command is named (CLI11 alone said "A subcommand is required"), exit status 2.
add_test(NAME app.cli_bad_usage_exit_2
         COMMAND sh -c "$<TARGET_FILE:reachlab-cli> frobnicate 2>&1 | grep -q \"unknown command 'frobnicate'; the commands are synth\" && $<TARGET_FILE:reachlab-cli> frobnicate; test $? -eq 2")
set_tests_properties(app.cli_bad_usage_exit_2 PROPERTIES LABELS app)
# A misspelt source kind is the problem reported, not the missing --calib.
add_test(NAME app.cli_track_bad_source_named
         COMMAND sh -c "out=$($<TARGET_FILE:reachlab-cli> track --source bogus:thing 2>&1); rc=$?; echo \"$out\"; test $rc -eq 3 && echo \"$out\" | grep -q \"unknown source kind 'bogus'\" && ! echo \"$out\" | grep -q -- --calib")
set_tests_properties(app.cli_track_bad_source_named PROPERTIES LABELS app)
# OpenCV's own WARN/ERROR lines stay out of our output: one message, ours. The images are the
# opencv-doc stereo pairs (a setup package): /tmp, used before, held whatever other programs were
# writing there at the time (it failed once here while other programs wrote into /tmp).
add_test(NAME app.cli_no_opencv_log_lines
         COMMAND sh -c "out=$($<TARGET_FILE:reachlab-cli> track --source 'images:/usr/share/doc/opencv-doc/examples/data/left*.jpg,/usr/share/doc/opencv-doc/examples/data/right*.jpg' --calib /nonexistent/rig.yml 2>&1); echo \"$out\"; echo \"$out\" | grep -q 'rig.yml' && ! echo \"$out\" | grep -q -E '\\[ *(WARN|ERROR|INFO)'")
set_tests_properties(app.cli_no_opencv_log_lines PROPERTIES LABELS app)
add_test(NAME app.cli_skeleton_json COMMAND reachlab-cli skeleton --height 1.8 --json)
set_tests_properties(app.cli_skeleton_json PROPERTIES LABELS app PASS_REGULAR_EXPRESSION "\"subject_height_m\":1.8")
# The headless demo of the README: N frames of the synthetic performer, a PNG, exit 0.
add_test(NAME app.gui_screenshot COMMAND reachlab --demo imaginary-box --frames 20 --screenshot ${CMAKE_CURRENT_BINARY_DIR}/demo.png)
set_tests_properties(app.gui_screenshot PROPERTIES LABELS "app;gui" PASS_REGULAR_EXPRESSION "with GUI: 20 frames.*wrote ")
add_test(NAME app.gui_headless_rate COMMAND reachlab --headless --demo arm-flex --frames 20)
set_tests_properties(app.gui_headless_rate PROPERTIES LABELS app PASS_REGULAR_EXPRESSION "headless: 20 frames")
add_test(NAME app.gui_unknown_motion_fails
         COMMAND sh -c "$<TARGET_FILE:reachlab> --headless --demo no-such-motion --frames 5 2>&1 | grep -q \"unknown motion 'no-such-motion'\" && $<TARGET_FILE:reachlab> --headless --demo no-such-motion --frames 5; test $? -eq 3")
set_tests_properties(app.gui_unknown_motion_fails PROPERTIES LABELS app)
# The window's run says on the terminal too why the source did not open (it printed nothing).
add_test(NAME app.gui_unknown_demo_says_why
         COMMAND sh -c "$<TARGET_FILE:reachlab> --demo no-such-motion --frames 5 --screenshot ${CMAKE_CURRENT_BINARY_DIR}/nodemo.png 2>&1 | grep -q \"reachlab: Cannot open the source: unknown motion 'no-such-motion'\"")
set_tests_properties(app.gui_unknown_demo_says_why PROPERTIES LABELS "app;gui")
# A missing session is reported as such (it said "could not write ...png"), exit status 3.
add_test(NAME app.gui_missing_session_exit_3
         COMMAND sh -c "out=$($<TARGET_FILE:reachlab> --open-session /nonexistent/s.h5 --frames 3 --screenshot ${CMAKE_CURRENT_BINARY_DIR}/nosession.png 2>&1); rc=$?; echo \"$out\"; test $rc -eq 3 && echo \"$out\" | grep -q 'cannot open the session /nonexistent/s.h5' && ! echo \"$out\" | grep -q 'could not write'")
set_tests_properties(app.gui_missing_session_exit_3 PROPERTIES LABELS "app;gui")
# Bad usage of the window's command line exits 2 with CLI11's message, as reachlab-cli does (it
# exited 105, CLI11's code for a value outside its set). No display needed: it stops parsing.
add_test(NAME app.gui_bad_usage_exits_2
         COMMAND sh -c "out=$($<TARGET_FILE:reachlab> --pik-body stilts 2>&1); rc=$?; echo \"$out\"; test $rc -eq 2 && echo \"$out\" | grep -q 'pik-body: stilts not in' && $<TARGET_FILE:reachlab> --room 7 >/dev/null 2>&1; test $? -eq 2")
set_tests_properties(app.gui_bad_usage_exits_2 PROPERTIES LABELS app)

# calibrate-stereo on OpenCV's real chessboard pairs (opencv-doc; 13 pairs, 9x6 inner corners).
# Debian may ship the images gzip-compressed: then a fixture decompresses them first.
set(opencv_stereo_dir /usr/share/doc/opencv-doc/examples/data)
if(NOT EXISTS ${opencv_stereo_dir}/left01.jpg AND EXISTS ${opencv_stereo_dir}/left01.jpg.gz)
  set(gunzipped ${CMAKE_CURRENT_BINARY_DIR}/opencv_stereo)
  add_test(NAME app.cli_calibrate_stereo_images COMMAND sh -c "mkdir -p '${gunzipped}' && for f in '${opencv_stereo_dir}'/left*.jpg.gz '${opencv_stereo_dir}'/right*.jpg.gz; do gzip -dc \"$f\" > '${gunzipped}'/$(basename \"$f\" .gz) || exit 1; done")
  set_tests_properties(app.cli_calibrate_stereo_images PROPERTIES LABELS app FIXTURES_SETUP opencv_stereo)
  set(opencv_stereo_dir ${gunzipped})
endif()
set(calibrate_cli $<TARGET_FILE:reachlab-cli> calibrate-stereo --board 9x6 --square 0.025)
add_test(NAME app.cli_calibrate_stereo_json
         COMMAND ${calibrate_cli} --left "${opencv_stereo_dir}/left*.jpg" --right "${opencv_stereo_dir}/right*.jpg"
                 --out ${CMAKE_CURRENT_BINARY_DIR}/opencv_calib.yml --json)
set_tests_properties(app.cli_calibrate_stereo_json PROPERTIES LABELS app FIXTURES_OPTIONAL opencv_stereo
  PASS_REGULAR_EXPRESSION "\"baseline_m\":0\\.0[5-9][0-9]*.*\"pairs_used\":13,.*\"rms\":0\\.[1-6][0-9]*")
# Bad input exits with status 3 and names the problem.
add_test(NAME app.cli_calibrate_stereo_no_match_exit_3
         COMMAND sh -c "$<TARGET_FILE:reachlab-cli> calibrate-stereo --left '/nonexistent/L*.jpg' --right '${opencv_stereo_dir}/right*.jpg' --square 0.025 --out /dev/null 2>&1; test $? -eq 3")
set_tests_properties(app.cli_calibrate_stereo_no_match_exit_3 PROPERTIES LABELS app)
add_test(NAME app.cli_calibrate_stereo_count_mismatch_exit_3
         COMMAND sh -c "$<TARGET_FILE:reachlab-cli> calibrate-stereo --left '${opencv_stereo_dir}/left1*.jpg' --right '${opencv_stereo_dir}/right0*.jpg' --square 0.025 --out /dev/null 2>&1 | grep -q 'matches 4 files but --right matches 9' && $<TARGET_FILE:reachlab-cli> calibrate-stereo --left '${opencv_stereo_dir}/left1*.jpg' --right '${opencv_stereo_dir}/right0*.jpg' --square 0.025 --out /dev/null; test $? -eq 3")
set_tests_properties(app.cli_calibrate_stereo_count_mismatch_exit_3 PROPERTIES LABELS app FIXTURES_OPTIONAL opencv_stereo)
add_test(NAME app.cli_calibrate_stereo_too_few_pairs_exit_3
         COMMAND sh -c "$<TARGET_FILE:reachlab-cli> calibrate-stereo --left '${opencv_stereo_dir}/left01.jpg' --right '${opencv_stereo_dir}/right01.jpg' --square 0.025 --out /dev/null; test $? -eq 3")
set_tests_properties(app.cli_calibrate_stereo_too_few_pairs_exit_3 PROPERTIES LABELS app FIXTURES_OPTIONAL opencv_stereo)
add_test(NAME app.cli_calibrate_stereo_bad_board_exit_2
         COMMAND sh -c "$<TARGET_FILE:reachlab-cli> calibrate-stereo --left 'a*' --right 'b*' --board 9by6 --square 0.025 --out /dev/null; test $? -eq 2")
set_tests_properties(app.cli_calibrate_stereo_bad_board_exit_2 PROPERTIES LABELS app)
add_test(NAME app.cli_calibrate_stereo_unreadable_image_exit_3
         COMMAND sh -c "d='${CMAKE_CURRENT_BINARY_DIR}/unreadable_calib' && mkdir -p \"$d\" && printf 'not a jpeg' > \"$d/L01.jpg\" && cp '${opencv_stereo_dir}/right01.jpg' \"$d/R01.jpg\" && $<TARGET_FILE:reachlab-cli> calibrate-stereo --left \"$d/L*.jpg\" --right \"$d/R*.jpg\" --square 0.025 --out /dev/null 2>&1 | grep -q 'L01.jpg: unreadable' && $<TARGET_FILE:reachlab-cli> calibrate-stereo --left \"$d/L*.jpg\" --right \"$d/R*.jpg\" --square 0.025 --out /dev/null; test $? -eq 3")
set_tests_properties(app.cli_calibrate_stereo_unreadable_image_exit_3 PROPERTIES LABELS app FIXTURES_OPTIONAL opencv_stereo)

# bench and evaluate (issue 10): every key of the documented JSON layout is present and numeric.
add_test(NAME app.cli_bench_json_keys
         COMMAND sh -c "$<TARGET_FILE:reachlab-cli> bench --json --repetitions 3 --warmup 1 | /usr/bin/python3 -c 'import json,sys; j=json.load(sys.stdin); keys=[\"analytic_us\",\"pik_iteration_us\",\"pik_iteration_legs_us\",\"pik_iteration_legs_clicked_us\",\"vision_320x240_ms\",\"vision_640x480_ms\",\"collision_10_boxes_us\",\"render_640x480_ms\",\"frame_640x480_ms\"]; objs=[j[k] for k in keys]+[j[\"pik_steps_us\"][s] for s in (\"1\",\"5\",\"10\",\"20\")]; ok=all(isinstance(o[f],(int,float)) and o[f]>0 for o in objs for f in (\"median\",\"p95\")) and isinstance(j[\"cpu\"],str) and j[\"cpu\"]; sys.exit(0 if ok else 1)'")
set_tests_properties(app.cli_bench_json_keys PROPERTIES LABELS app)
add_test(NAME app.cli_evaluate_json_keys
         COMMAND sh -c "$<TARGET_FILE:reachlab-cli> evaluate --motion arm-flex --seconds 0.5 --json | /usr/bin/python3 -c 'import json,sys; j=json.load(sys.stdin); num=lambda o: isinstance(o[\"rmse\"],(int,float)) and isinstance(o[\"std\"],(int,float)); v=j[\"vision\"]; ok=j[\"frames\"]>=15 and all(num(v[k]) for k in (\"head_mm\",\"wrist_left_mm\",\"wrist_right_mm\")); t=[\"wrist_left_mm\",\"wrist_right_mm\",\"elbow_left_mm\",\"elbow_right_mm\",\"shoulder_left_mm\",\"shoulder_right_mm\",\"head_mm\",\"com_mm\"]; ok=ok and all(num(j[\"solvers\"][s][\"goal\"][w]) for s in (\"analytic\",\"pik1\",\"pik5\",\"pik10\",\"pik20\") for w in t[:2]) and all(num(j[\"solvers\"][s][\"truth\"][k]) for s in (\"analytic\",\"pik1\",\"pik5\",\"pik10\",\"pik20\") for k in t); sys.exit(0 if ok else 1)'")
set_tests_properties(app.cli_evaluate_json_keys PROPERTIES LABELS app)
# A clip with no merged frames (hands crossing, a hand at the face) says so, not "RMS 0.0 mm".
add_test(NAME app.cli_evaluate_no_merged_frames_said
         COMMAND reachlab-cli evaluate --motion squat-pick --seconds 0.2 --resolution 320x240)
set_tests_properties(app.cli_evaluate_no_merged_frames_said PROPERTIES LABELS app PASS_REGULAR_EXPRESSION
                     "merged frames \\(hands crossing / at the face\\): none in this clip")
# An unknown motion exits with status 3 and lists the built-in motions.
add_test(NAME app.cli_evaluate_bad_motion_exit_3
         COMMAND sh -c "$<TARGET_FILE:reachlab-cli> evaluate --motion no-such-motion 2>&1 | grep -q 'built-in motions: .*imaginary-box' && $<TARGET_FILE:reachlab-cli> evaluate --motion no-such-motion; test $? -eq 3")
set_tests_properties(app.cli_evaluate_bad_motion_exit_3 PROPERTIES LABELS app)
# --analytic-settings: a value out of range exits 3 naming the file and the field; a good file
# changes the analytic posture (support weights 0 against the default's).
add_test(NAME app.cli_evaluate_analytic_settings
         COMMAND sh -c "d='${CMAKE_CURRENT_BINARY_DIR}/analytic_settings' && mkdir -p \"$d\" && printf '{\"pelvis_flexion_share\": 2}' > \"$d/bad.json\" && $<TARGET_FILE:reachlab-cli> evaluate --motion squat-pick --seconds 0.2 --analytic-settings \"$d/bad.json\" 2>&1 | grep -q 'bad.json: .*pelvis_flexion_share' && printf '{\"support_weight\": 0, \"lateral_support_weight\": 0}' > \"$d/good.json\" && a=$($<TARGET_FILE:reachlab-cli> --json evaluate --motion squat-pick --seconds 1 --resolution 320x240 | /usr/bin/python3 -c 'import json,sys; print(json.load(sys.stdin)[\"solvers\"][\"analytic\"][\"truth\"][\"com_mm\"][\"rmse\"])') && b=$($<TARGET_FILE:reachlab-cli> --json evaluate --motion squat-pick --seconds 1 --resolution 320x240 --analytic-settings \"$d/good.json\" | /usr/bin/python3 -c 'import json,sys; print(json.load(sys.stdin)[\"solvers\"][\"analytic\"][\"truth\"][\"com_mm\"][\"rmse\"])') && test \"$a\" != \"$b\" && $<TARGET_FILE:reachlab-cli> evaluate --motion squat-pick --seconds 0.2 --analytic-settings \"$d/bad.json\"; test $? -eq 3")
set_tests_properties(app.cli_evaluate_analytic_settings PROPERTIES LABELS app)
# --pik-settings: the same for the numeric IK (a legged body's option out of range is named with
# the file; the pelvis rhythm 2.5 against the default's 1 changes the PIK's posture).
add_test(NAME app.cli_evaluate_pik_settings
         COMMAND sh -c "d='${CMAKE_CURRENT_BINARY_DIR}/pik_settings' && mkdir -p \"$d\" && printf '{\"body\": {\"pelvis_rhythm\": 9}}' > \"$d/bad.json\" && $<TARGET_FILE:reachlab-cli> evaluate --motion squat-pick --seconds 0.2 --pik-settings \"$d/bad.json\" 2>&1 | grep -q 'bad.json: .*pelvis_rhythm' && printf '{\"body\": {\"pelvis_rhythm\": 2.5}}' > \"$d/good.json\" && a=$($<TARGET_FILE:reachlab-cli> --json evaluate --motion squat-pick --seconds 2 --resolution 320x240 | /usr/bin/python3 -c 'import json,sys; print(json.load(sys.stdin)[\"solvers\"][\"pik5\"][\"truth\"][\"pelvis_mm\"][\"rmse\"])') && b=$($<TARGET_FILE:reachlab-cli> --json evaluate --motion squat-pick --seconds 2 --resolution 320x240 --pik-settings \"$d/good.json\" | /usr/bin/python3 -c 'import json,sys; print(json.load(sys.stdin)[\"solvers\"][\"pik5\"][\"truth\"][\"pelvis_mm\"][\"rmse\"])') && test \"$a\" != \"$b\" && $<TARGET_FILE:reachlab-cli> evaluate --motion squat-pick --seconds 0.2 --pik-settings \"$d/bad.json\"; test $? -eq 3")
set_tests_properties(app.cli_evaluate_pik_settings PROPERTIES LABELS app)
# --typed-height: the operator types the measured stature (here exactly): the skeleton's height
# is the performer's; without it the head click's height is ~1 % short; a height error that is
# not a number of millimetres in [0, 100] is refused, named.
add_test(NAME app.cli_evaluate_typed_height
         COMMAND sh -c "$<TARGET_FILE:reachlab-cli> --json evaluate --motion squat-pick --seconds 0.2 --resolution 320x240 --typed-height 0 | /usr/bin/python3 -c 'import json,sys; c=json.load(sys.stdin)[\"calibration\"]; assert c[\"typed_height_m\"] == 1.75 and abs(c[\"subject_height_error_mm\"]) < 1e-6, c' && $<TARGET_FILE:reachlab-cli> --json evaluate --motion squat-pick --seconds 0.2 --resolution 320x240 | /usr/bin/python3 -c 'import json,sys; c=json.load(sys.stdin)[\"calibration\"]; assert c[\"typed_height_m\"] is None and abs(c[\"subject_height_error_mm\"]) > 1e-3 and \"thigh_error_mm\" in c, c' && $<TARGET_FILE:reachlab-cli> evaluate --motion squat-pick --seconds 0.2 --typed-height -1 2>&1 | grep -q 'typed-height: Value -1 not in range' ")
set_tests_properties(app.cli_evaluate_typed_height PROPERTIES LABELS app)
# evaluate --suite: one table for every clip; a tiny suite (0.2 s of each clip at 320x240): the
# 13 built-in motions and the CMU clips of ../shared/data/bvh, tuning subset and held-out apart.
set(shared_bvh_dir ${PROJECT_SOURCE_DIR}/../shared/data/bvh)
if(NOT EXISTS ${shared_bvh_dir})
  set(shared_bvh_dir ${PROJECT_SOURCE_DIR}/../../shared/data/bvh)  # a worktree one level deeper
endif()
add_test(NAME app.cli_evaluate_suite_json
         COMMAND sh -c "$<TARGET_FILE:reachlab-cli> --json evaluate --suite --bvh-dir '${shared_bvh_dir}' --seconds 0.2 --resolution 320x240 | /usr/bin/python3 -c 'import json,sys; j=json.load(sys.stdin); c=j[\"clips\"]; names=[x[\"motion\"] for x in c]; ok=len(c)==17 and \"squat-pick\" in names and sum(x[\"set\"]==\"tuning\" for x in c)==6 and all(isinstance(x[\"evaluation\"][\"solvers\"][\"pik5\"][\"truth\"][\"wrist_left_mm\"][\"rmse\"],(int,float)) for x in c) and all(k in j[\"summary\"] for k in (\"tuning_in_place\",\"held_out_in_place\",\"not_in_place\")) and j[\"summary\"][\"tuning_in_place\"][\"clips\"]+j[\"summary\"][\"held_out_in_place\"][\"clips\"]+j[\"summary\"][\"not_in_place\"][\"clips\"]==17; sys.exit(0 if ok else 1)'")
set_tests_properties(app.cli_evaluate_suite_json PROPERTIES LABELS app)
add_test(NAME app.cli_evaluate_suite_text
         COMMAND reachlab-cli evaluate --suite --seconds 0.2 --resolution 320x240)
set_tests_properties(app.cli_evaluate_suite_text PROPERTIES LABELS app
  PASS_REGULAR_EXPRESSION "squat-pick +T .*tuning subset, in place \\(issue 17 acceptance\\): [0-9]+ clips.*held out, in place")
# track on a BVH clip (synth:FILE.bvh): the real person's motion through vision and IK, recorded.
add_test(NAME app.cli_track_bvh_source
         COMMAND sh -c "d='${CMAKE_CURRENT_BINARY_DIR}/track_bvh' && mkdir -p \"$d\" && rm -f \"$d/cmu.h5\" && $<TARGET_FILE:reachlab-cli> track --source 'synth:${shared_bvh_dir}/cmu_115_02.bvh' --frames 5 --out \"$d/cmu.h5\" && /usr/bin/python3 -c 'import h5py,sys; f=h5py.File(sys.argv[1]); assert f[\"frames/truth/p_W\"].shape[0]==5, f[\"frames/truth/p_W\"].shape' \"$d/cmu.h5\"")
set_tests_properties(app.cli_track_bvh_source PROPERTIES LABELS app)
# The room column (issue 21): every clip also in the textured room, its vision row and summary;
# beside --background room it is a usage error.
add_test(NAME app.cli_evaluate_suite_room_column
         COMMAND sh -c "$<TARGET_FILE:reachlab-cli> --json evaluate --suite --room-column --seconds 0.2 --resolution 320x240 | /usr/bin/python3 -c 'import json,sys; j=json.load(sys.stdin); c=j[\"clips\"]; ok=len(c)==14 and all(isinstance(x[\"room\"][\"vision\"][\"head_mm\"][\"rmse\"],(int,float)) and x[\"room\"][\"background\"][\"scene\"]==\"room\" for x in c) and j[\"summary\"][\"tuning_in_place\"][\"room\"][\"clips\"]==6; sys.exit(0 if ok else 1)' && $<TARGET_FILE:reachlab-cli> evaluate --suite --room-column --background room; test $? -eq 2")
set_tests_properties(app.cli_evaluate_suite_room_column PROPERTIES LABELS app)
add_test(NAME app.cli_evaluate_suite_bad_dir_exit_2
         COMMAND sh -c "$<TARGET_FILE:reachlab-cli> evaluate --suite --bvh-dir /nonexistent/clips; test $? -eq 2")
set_tests_properties(app.cli_evaluate_suite_bad_dir_exit_2 PROPERTIES LABELS app)
# reachlab-cli synth: the synthetic performer's frames, ground truth and rig on disk.
add_test(NAME app.cli_synth_json
         COMMAND sh -c "d='${CMAKE_CURRENT_BINARY_DIR}/synth_out' && rm -rf \"$d\" && $<TARGET_FILE:reachlab-cli> --json synth --motion arm-flex --seconds 0.2 --resolution 320x240 --out \"$d\" && test -f \"$d/left_000006.png\" && test -f \"$d/right_000006.png\" && test -f \"$d/rig_calibration.yml\" && grep -q '\"wrist_left\"' \"$d/ground_truth.json\"")
set_tests_properties(app.cli_synth_json PROPERTIES LABELS app PASS_REGULAR_EXPRESSION "\"frames\":7")
add_test(NAME app.cli_synth_bad_bvh_exit_3
         COMMAND sh -c "d='${CMAKE_CURRENT_BINARY_DIR}/synth_bad' && mkdir -p \"$d\" && printf 'HIERARCHY\\nROOT Hips\\n{\\n OFFSET 0 0\\n}\\n' > \"$d/bad.bvh\" && $<TARGET_FILE:reachlab-cli> synth --motion \"$d/bad.bvh\" --out \"$d/out\" 2>&1 | grep -q 'bad.bvh:5: expected a number' && $<TARGET_FILE:reachlab-cli> synth --motion \"$d/bad.bvh\" --out \"$d/out\"; test $? -eq 3")
set_tests_properties(app.cli_synth_bad_bvh_exit_3 PROPERTIES LABELS app)
add_test(NAME app.cli_synth_unknown_motion_exit_3
         COMMAND sh -c "$<TARGET_FILE:reachlab-cli> synth --motion moonwalk --out '${CMAKE_CURRENT_BINARY_DIR}/synth_unknown'; test $? -eq 3")
set_tests_properties(app.cli_synth_unknown_motion_exit_3 PROPERTIES LABELS app)
# A malformed BVH file exits with status 3 and names the file and line.
add_test(NAME app.cli_evaluate_bad_bvh_exit_3
         COMMAND sh -c "f='${CMAKE_CURRENT_BINARY_DIR}/bad_motion.bvh' && printf 'HIERARCHY\\nnonsense\\n' > \"$f\" && $<TARGET_FILE:reachlab-cli> evaluate --motion \"$f\" 2>&1 | grep -q 'bad_motion.bvh:2' && $<TARGET_FILE:reachlab-cli> evaluate --motion \"$f\"; test $? -eq 3")
set_tests_properties(app.cli_evaluate_bad_bvh_exit_3 PROPERTIES LABELS app)

# QTest-driven tests of the workstation (MainWindow, PipelineController) under xvfb-run.
file(GLOB app_gui_tests CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*_test.cpp)
if(app_gui_tests)
  add_executable(reachlab_app_gui_tests ${app_gui_tests} ${CMAKE_CURRENT_SOURCE_DIR}/../widgets/gui_main.cpp)
  target_link_libraries(reachlab_app_gui_tests PRIVATE reachlab_app_gui reachlab_test_support Qt5::Test GTest::gtest)
  # What the tests inspect in the widgets (widgets/src/scene_view_access.h).
  target_include_directories(reachlab_app_gui_tests PRIVATE ${PROJECT_SOURCE_DIR}/widgets/src)
  # The executables, for tests that run them as a user would (bvh_rest_pose_app_test.cpp).
  target_compile_definitions(reachlab_app_gui_tests PRIVATE REACHLAB_CLI="$<TARGET_FILE:reachlab-cli>")
  add_dependencies(reachlab_app_gui_tests reachlab-cli)
  reachlab_target_defaults(reachlab_app_gui_tests)
  if(NOT REACHLAB_TESTS_GUI)
    target_compile_definitions(reachlab_app_gui_tests PRIVATE REACHLAB_GUI_TESTS_DISABLED=1)
  endif()
  gtest_discover_tests(reachlab_app_gui_tests DISCOVERY_TIMEOUT 60 DISCOVERY_MODE PRE_TEST)
  # 300 s: on this shared 2-core machine (load 8-9) one of these once took over 120 s.
  reachlab_label_discovered_tests(reachlab_app_gui_tests "app;gui" TIMEOUT 300 SKIP_RETURN_CODE 77)
endif()

# reachlab --report-rate: the headless and the windowed pipeline on the same clip, alternately,
# both rates printed (the numbers depend on the machine; the test checks both are measured).
add_test(NAME app.gui_report_rate COMMAND reachlab --demo arm-flex --frames 30 --report-rate --rounds 2)
set_tests_properties(app.gui_report_rate PROPERTIES LABELS "app;gui"
  PASS_REGULAR_EXPRESSION "round 2 headless: 30 frames.*rate arm-flex, 30 frames x 2 rounds: headless [0-9.]+ frames/s, with GUI [0-9.]+ frames/s")
# --scene: a built-in scene by name; an unknown one fails and names the built-in scenes.
add_test(NAME app.gui_screenshot_scene COMMAND reachlab --demo forward-reach --scene behind-cube --frames 20 --screenshot ${CMAKE_CURRENT_BINARY_DIR}/scene.png)
set_tests_properties(app.gui_screenshot_scene PROPERTIES LABELS "app;gui" PASS_REGULAR_EXPRESSION "with GUI: 20 frames.*wrote ")
add_test(NAME app.gui_unknown_scene_fails COMMAND sh -c "$<TARGET_FILE:reachlab> --headless --demo arm-flex --scene no-such-scene --frames 5 2>&1 | grep -q 'behind-cube' && $<TARGET_FILE:reachlab> --headless --demo arm-flex --scene no-such-scene --frames 5; test $? -eq 3")
set_tests_properties(app.gui_unknown_scene_fails PROPERTIES LABELS app)
# The window run on a bad input file (scripts/gui_trials.py): exit 3 as --headless and
# --open-session say, the reader's message on the terminal, and still the screenshot of the window
# with its error banner. A scene, a BVH path that is a directory (it said "unknown motion"), and
# a skeleton map that is a directory (CLI11's exit 105 before).
add_test(NAME app.gui_bad_input_files_exit_3
         COMMAND sh -c "d='${CMAKE_CURRENT_BINARY_DIR}/gui_bad_input' && rm -rf \"$d\" && mkdir -p \"$d/folder.bvh\" \"$d/map\" && echo garbage > \"$d/scene.json\" && \
for args in \"--scene $d/scene.json\" \"--bvh $d/folder.bvh\" \"--bvh ${shared_bvh_dir}/cmu_115_02.bvh --skeleton-map $d/map\"; do \
  rm -f \"$d/shot.png\"; out=$($<TARGET_FILE:reachlab> --no-settings $args --frames 5 --screenshot \"$d/shot.png\" 2>&1); rc=$?; echo \"$args -> exit $rc: $out\"; \
  test $rc -eq 3 && test -s \"$d/shot.png\" || exit 1; \
  case \"$args\" in --scene*) echo \"$out\" | grep -q 'scene.json: not valid JSON' || exit 1;; --bvh*--skeleton*) echo \"$out\" | grep -q 'map.*is a directory' || exit 1;; *) echo \"$out\" | grep -q 'folder.bvh.*is a directory' || exit 1;; esac; \
done")
set_tests_properties(app.gui_bad_input_files_exit_3 PROPERTIES LABELS "app;gui")

# Session-file options on a folder output are refused by name (--images none wrote every PNG).
add_test(NAME app.cli_synth_session_options_need_a_session_file
         COMMAND sh -c "out=$($<TARGET_FILE:reachlab-cli> synth --motion arm-flex --seconds 0.2 --images none --out '${CMAKE_CURRENT_BINARY_DIR}/synth_folder' 2>&1); rc=$?; echo \"$out\"; test $rc -eq 2 && echo \"$out\" | grep -q -- '--images: applies to a session file'")
set_tests_properties(app.cli_synth_session_options_need_a_session_file PROPERTIES LABELS app)
# `info` reads /frames/vision back: the share of frames each effector was measured in.
add_test(NAME app.cli_info_reports_vision_tracks
         COMMAND sh -c "d='${CMAKE_CURRENT_BINARY_DIR}/info_vision' && rm -rf \"$d\" && mkdir -p \"$d\" && $<TARGET_FILE:reachlab-cli> synth --motion arm-flex --seconds 0.5 --images none --out \"$d/s.h5\" > /dev/null && $<TARGET_FILE:reachlab-cli> info \"$d/s.h5\" | grep -E 'vision +ran on 1[0-9] frames; measured head 100.0 %'")
set_tests_properties(app.cli_info_reports_vision_tracks PROPERTIES LABELS app)
# A session whose /frames object header is damaged: `info` exits 3 with our message, and
# libhdf5 stays quiet at exit (it printed "HDF5: infinite loop closing library" and a line of
# interface names after such a failure while an automatic error function was installed).
add_test(NAME app.cli_damaged_session_clean_exit
         COMMAND sh -c "d='${CMAKE_CURRENT_BINARY_DIR}/damaged_session' && rm -rf \"$d\" && mkdir -p \"$d\" && $<TARGET_FILE:reachlab-cli> synth --motion arm-flex --seconds 0.3 --resolution 320x240 --out \"$d/good.h5\" > /dev/null && /usr/bin/python3 -c \"import h5py,sys; f=h5py.File(sys.argv[1],'r'); a=h5py.h5o.get_info(f['frames'].id).addr; f.close(); b=bytearray(open(sys.argv[1],'rb').read()); b[a+20:a+28]=bytes(x ^ 255 for x in b[a+20:a+28]); open(sys.argv[2],'wb').write(b)\" \"$d/good.h5\" \"$d/bad.h5\" && $<TARGET_FILE:reachlab-cli> info \"$d/bad.h5\" 2> \"$d/stderr.txt\"; rc=$?; cat \"$d/stderr.txt\"; test $rc -eq 3 && grep -q 'bad.h5: damaged session file' \"$d/stderr.txt\" && ! grep -q 'infinite loop' \"$d/stderr.txt\"")
set_tests_properties(app.cli_damaged_session_clean_exit PROPERTIES LABELS app)

# The ergonomic evaluation of a recorded session, end to end (docs/ergonomics.md): a short
# forward-reach on the workbench, then the report for the subject and the 5th-percentile woman.
set(ergo_session ${CMAKE_CURRENT_BINARY_DIR}/ergonomics_forward_reach.h5)
set(ergo_html ${CMAKE_CURRENT_BINARY_DIR}/ergonomics_html)
add_test(NAME app.cli_ergonomics_record
         COMMAND sh -c "rm -f '${ergo_session}' && $<TARGET_FILE:reachlab-cli> synth --motion forward-reach --seconds 2 --scene workbench --images none --resolution 320x240 --out '${ergo_session}'")
set_tests_properties(app.cli_ergonomics_record PROPERTIES LABELS app FIXTURES_SETUP ergonomics_session)
add_test(NAME app.cli_ergonomics_html_and_json
         COMMAND sh -c "rm -rf '${ergo_html}' && $<TARGET_FILE:reachlab-cli> --json ergonomics '${ergo_session}' --manikin subject --manikin f05 --html '${ergo_html}' > '${ergo_html}.json' && grep -q '\"verdict\": \"neither\"' '${ergo_html}.json' && grep -q '\"id\": \"f05\"' '${ergo_html}.json' && grep -q 'data:image/png;base64' '${ergo_html}/ergonomics.html' && test -s '${ergo_html}/ergonomics_targets.csv'")
set_tests_properties(app.cli_ergonomics_html_and_json PROPERTIES LABELS app FIXTURES_REQUIRED ergonomics_session)
add_test(NAME app.cli_ergonomics_unknown_manikin_exit_2
         COMMAND sh -c "$<TARGET_FILE:reachlab-cli> ergonomics '${ergo_session}' --manikin x99 > /dev/null 2>&1; test $? -eq 2")
set_tests_properties(app.cli_ergonomics_unknown_manikin_exit_2 PROPERTIES LABELS app FIXTURES_REQUIRED ergonomics_session)
# The same evaluation in the workstation's session window, and the live prediction after the
# frames, each ending in a screenshot (as docs/ergonomics.md scripts them).
add_test(NAME app.gui_ergonomics_session_screenshot
         COMMAND reachlab --no-settings --open-session ${ergo_session} --ergonomics subject,f05 --envelope 6
                 --screenshot ${CMAKE_CURRENT_BINARY_DIR}/ergonomics_session.png)
set_tests_properties(app.gui_ergonomics_session_screenshot PROPERTIES LABELS "app;gui" FIXTURES_REQUIRED ergonomics_session
  PASS_REGULAR_EXPRESSION "Evaluated [0-9]+ frames for 2 bodies.*wrote ")
add_test(NAME app.gui_ergonomics_predict_screenshot
         COMMAND reachlab --no-settings --scene workbench --demo forward-reach --frames 10 --predict f05 --envelope 6
                 --screenshot ${CMAKE_CURRENT_BINARY_DIR}/ergonomics_predict.png)
set_tests_properties(app.gui_ergonomics_predict_screenshot PROPERTIES LABELS "app;gui"
  PASS_REGULAR_EXPRESSION "Predicted 4 targets for f05.*Envelope of f05: [0-9]+ L.*wrote ")
add_test(NAME app.cli_ergonomics_missing_session_exit_3
         COMMAND sh -c "$<TARGET_FILE:reachlab-cli> ergonomics /nonexistent/session.h5 > /dev/null 2>&1; test $? -eq 3")
set_tests_properties(app.cli_ergonomics_missing_session_exit_3 PROPERTIES LABELS app)
