# ctest tests of cpgwalk-gait, included from cpp/sim/apps/CMakeLists.txt when
# CPGWALK_BUILD_TESTS is on. Bad input must exit 2 with a message that names the problem;
# a real short walk must not fall and must walk at the expected speed.
set(_gait_tests_dir ${CMAKE_CURRENT_LIST_DIR})
set(_gait_data_dir ${PROJECT_SOURCE_DIR}/tests/cpp/data)
set(_gait_out_dir ${CMAKE_CURRENT_BINARY_DIR}/test_output)
file(MAKE_DIRECTORY ${_gait_out_dir})

# gait_expect_usage_error(<name> <regex> <args>...): exit code 2, stderr matches <regex>.
function(gait_expect_usage_error name regex)
  add_test(NAME gait.${name}
           COMMAND ${CMAKE_COMMAND} -DEXE=$<TARGET_FILE:cpgwalk-gait> -DEXPECT_RC=2
                   "-DEXPECT_REGEX=${regex}" -P ${_gait_tests_dir}/expect_exit.cmake -- ${ARGN})
  set_tests_properties(gait.${name} PROPERTIES LABELS "gait" TIMEOUT 60)
endfunction()

gait_expect_usage_error(flag.unknown "unknown flag '--bogus'" --bogus)
gait_expect_usage_error(flag.missing_value "--vx: missing value" --vx)
gait_expect_usage_error(flag.value_is_a_flag "--seconds: missing value" --seconds --quiet)
gait_expect_usage_error(flag.non_numeric "--vx: expected a finite number, got 'fast'" --vx fast)
gait_expect_usage_error(flag.non_finite "--vy: expected a finite number, got 'nan'" --vy nan)
gait_expect_usage_error(flag.negative_seconds "--seconds: -1 must be in" --seconds -1)
gait_expect_usage_error(flag.negative_stand "--stand-seconds: -0.5 must be >= 0" --stand-seconds -0.5)
gait_expect_usage_error(flag.negative_seed "--seed: expected a non-negative integer" --seed -3)
gait_expect_usage_error(flag.unknown_scenario "--scenario: unknown scenario 'q'" --scenario q)
gait_expect_usage_error(flag.vx_out_of_range
  "--vx = 0.5 m/s is outside the allowed range \\[-0.2, 0.266667\\] m/s" --vx 0.5)
gait_expect_usage_error(flag.vtheta_out_of_range "--vtheta = -1 rad/s is outside the allowed range"
  --vtheta -1)
gait_expect_usage_error(flag.step_duration "--step-duration: 0.6 s is outside" --step-duration 0.6)
gait_expect_usage_error(flag.unknown_param "--param: unknown walk parameter 'stiffness'"
  --param stiffness=1)
gait_expect_usage_error(flag.param_out_of_range "--param: walk parameter 'com_height'"
  --param com_height=0.9)
gait_expect_usage_error(flag.schedule_and_velocity "--schedule and --vx/--vy/--vtheta are exclusive"
  --vx 0.1 --schedule ${_gait_data_dir}/gait_schedule_ok.txt)
# The accepted list is the presets' own (physics_settings.cpp); its first entries are checked
# so that a new preset at its end needs no edit here.
gait_expect_usage_error(flag.unknown_physics
  "--physics: unknown physics preset 'moon' \\(accepted: default, iterations20, anchor, dt200_rows, " --physics moon)
gait_expect_usage_error(flag.iterations_out_of_range "--iterations" --iterations 0)
gait_expect_usage_error(flag.model_missing "--model: cannot read" --model ${_gait_out_dir}/no_such.urdf)
# A robot that does not exist is refused before any world is built, naming it and the known robots.
gait_expect_usage_error(flag.unknown_robot "--robot: unknown robot 'nobot' \\(known: coman" --robot nobot)
gait_expect_usage_error(flag.missing_robot_file "--robot: robot '${_gait_out_dir}/no_such.toml': no such robot file"
  --robot ${_gait_out_dir}/no_such.toml)
gait_expect_usage_error(flag.bad_robot_file "--robot: .*pendulum.urdf" --robot ${_gait_data_dir}/pendulum.urdf)

gait_expect_usage_error(schedule.unreadable "no_such_schedule.txt: cannot read the schedule file"
  --schedule ${_gait_data_dir}/no_such_schedule.txt)
gait_expect_usage_error(schedule.bad_columns "gait_schedule_bad_columns.txt:3: expected 4 columns"
  --schedule ${_gait_data_dir}/gait_schedule_bad_columns.txt)
gait_expect_usage_error(schedule.bad_number
  "gait_schedule_bad_number.txt:2: vx: expected a finite number, got 'fast'"
  --schedule ${_gait_data_dir}/gait_schedule_bad_number.txt)
gait_expect_usage_error(schedule.non_increasing
  "gait_schedule_nonincreasing.txt:4: t_start_s must increase strictly"
  --schedule ${_gait_data_dir}/gait_schedule_nonincreasing.txt)
gait_expect_usage_error(schedule.out_of_range
  "gait_schedule_out_of_range.txt:3: vy = 0.2 m/s is outside the allowed range"
  --schedule ${_gait_data_dir}/gait_schedule_out_of_range.txt)
gait_expect_usage_error(schedule.empty "gait_schedule_empty.txt: no command in the schedule"
  --schedule ${_gait_data_dir}/gait_schedule_empty.txt)

# Outputs are opened before the run: a directory given as a file fails at once.
gait_expect_usage_error(output.summary_is_a_directory "--summary: cannot write '.*': it is a directory"
  --summary ${_gait_out_dir} --seconds 2)
# A policy file cut short names the line and the sizes (the C++ unit tests cover the rest).
gait_expect_usage_error(policy.truncated
  "--policy: .*policy_truncated.txt: truncated after line 3: mean needs 100 numbers, the file ends after 3"
  --policy ${_gait_data_dir}/policy_truncated.txt --seconds 2)

add_test(NAME gait.help COMMAND cpgwalk-gait --help)
set_tests_properties(gait.help PROPERTIES LABELS "gait"
                     PASS_REGULAR_EXPRESSION "Schedule file: one command per line")

# A real 10 s walk on flat ground at vx = 0.2 m/s (1 s standing, 9 s walking).
# Measured: mean vx 0.182 m/s for seeds 0 and 1 and observation noise 0 and 0.1, and
# 0.183 m/s at half the physics step: the spread is under 0.002 m/s. It is below 0.2
# because the engine's command filter (gain 0.2 per step) ramps the latched command up:
# its time average over these 9 s is 0.174 m/s (planned_velocity), and COMAN walks at
# ~1.05 of the latched command (0.210 m/s steady state in a 60 s walk). The window
# [0.16, 0.20] is +-0.02 m/s around the measurement: it catches a robot that shuffles or
# runs away from its plan, not Bullet's noise. Heading drift measured 0.004 rad/s.
add_test(NAME gait.walk_forward_10s
         COMMAND ${CMAKE_COMMAND} -DEXE=$<TARGET_FILE:cpgwalk-gait>
                 -DSUMMARY=${_gait_out_dir}/walk_forward_10s.json
                 -DCSV=${_gait_out_dir}/walk_forward_10s.csv
                 "-DCSV_COLUMNS=time_s|state|support_foot|phase|com_ref_x_m|zmp_ref_y_m|rfoot_ref_yaw_rad|base_x_m|com_x_m|rcop_x_m|target_RKneeSag_rad|q_LElbj_rad"
                 -DCSV_MIN_ROWS=2001
                 "-DCHECKS=fell=OFF|scenario=a|sim_seconds=9.999..10.001|mean_velocity/0=0.16..0.20|mean_velocity/1=-0.02..0.02|mean_velocity/2=-0.03..0.03|commanded_velocity/0=0.2..0.2|steps_taken=28..32|mean_step_duration_s=0.29..0.31|ik_failures=0..0|!settings/step_adjustment"
                 -P ${_gait_tests_dir}/check_summary.cmake
                 -- --scenario a --vx 0.2 --vy 0 --vtheta 0 --seconds 10 --quiet)
set_tests_properties(gait.walk_forward_10s PROPERTIES LABELS "gait" TIMEOUT 300)

# The same walk under the 1/200 s preset (its engine still at 200 Hz: one physics step
# per update); the summary names the physics it ran.
add_test(NAME gait.walk_forward_10s_dt200_rows
         COMMAND ${CMAKE_COMMAND} -DEXE=$<TARGET_FILE:cpgwalk-gait>
                 -DSUMMARY=${_gait_out_dir}/walk_forward_10s_dt200_rows.json
                 "-DCHECKS=fell=OFF|settings/physics_preset=dt200_rows|settings/solver_iterations=12..12|settings/physics_dt_s=0.005..0.005|settings/physics_steps_per_update=1..1|mean_velocity/0=0.16..0.20|mean_velocity/1=-0.02..0.02|steps_taken=28..32"
                 -P ${_gait_tests_dir}/check_summary.cmake
                 -- --scenario a --vx 0.2 --vy 0 --vtheta 0 --seconds 10 --physics dt200_rows --quiet)
set_tests_properties(gait.walk_forward_10s_dt200_rows PROPERTIES LABELS "gait" TIMEOUT 300)

# The sample schedule: three segments (forward, forward + turn, in place), no fall, and
# the commanded velocity is the time average of the schedule over the 5 s of walking:
# vx (2 x 0.15 + 1.5 x 0.15 + 1.5 x 0) / 5 = 0.105, vtheta 1.5 x 0.2 / 5 = 0.06.
add_test(NAME gait.schedule_walk
         COMMAND ${CMAKE_COMMAND} -DEXE=$<TARGET_FILE:cpgwalk-gait>
                 -DSUMMARY=${_gait_out_dir}/schedule_walk.json
                 "-DCHECKS=fell=OFF|segments#3|segments/0/schedule_line=3|segments/2/schedule_line=5|commanded_velocity/0=0.10499..0.10501|commanded_velocity/2=0.05999..0.06001"
                 -P ${_gait_tests_dir}/check_summary.cmake
                 -- --schedule ${_gait_data_dir}/gait_schedule_ok.txt --seconds 6 --quiet)
set_tests_properties(gait.schedule_walk PROPERTIES LABELS "gait" TIMEOUT 300)

# cpgwalk-footholds (a diagnostic of the build tree): COMAN's walk runs, its header and its
# last row (1.5 s: 0.5 s of walking) come out.
if(TARGET cpgwalk-footholds)
  add_test(NAME gait.footholds_csv COMMAND cpgwalk-footholds --vx 0.1 --seconds 1.5)
  set_tests_properties(gait.footholds_csv PROPERTIES LABELS "gait" TIMEOUT 120
                       PASS_REGULAR_EXPRESSION "^t_s,state,support,.*,swAnkSag_err\n.*\n1\\.5000,[0-9]")
endif()

# The engine's step adjustment (--step-adjustment-*; engine::StepAdjustment): bad values
# are refused naming the flag, the value and the engine's range (Python's: a bound > 0).
gait_expect_usage_error(flag.step_adjustment_gain
  "--step-adjustment-gain: 3 is outside the accepted \\[0, 2\\]" --step-adjustment-gain 3)
gait_expect_usage_error(flag.step_adjustment_max_m
  "--step-adjustment-max-m: 0 is outside the accepted \\(0, 0.5\\] m" --step-adjustment-max-m 0)
gait_expect_usage_error(flag.step_adjustment_deadband_m
  "--step-adjustment-deadband-m: -0.01 is outside the accepted \\[0, 0.5\\] m" --step-adjustment-deadband-m -0.01)
gait_expect_usage_error(flag.step_adjustment_non_finite
  "--step-adjustment-gain: expected a finite number, got 'nan'" --step-adjustment-gain nan)

# Policy files as `cpgwalk export-policy` writes a policy trained with the step adjustment
# (format 3): the shipped policy's export with the field added to its header.
set(_gait_shipped_policy ${PROJECT_SOURCE_DIR}/python/trainer/policies/coman_robust_ppo_psl.txt)
set_property(DIRECTORY APPEND PROPERTY CMAKE_CONFIGURE_DEPENDS ${_gait_shipped_policy})
function(gait_policy_with_step_adjustment out values)
  file(READ ${_gait_shipped_policy} text)
  string(REGEX REPLACE "^cpgwalk-mlp 2\n([^\n]*)\n" "cpgwalk-mlp 3\n\\1 step_adjustment ${values}\n" text "${text}")
  file(WRITE ${out} "${text}")
endfunction()
gait_policy_with_step_adjustment(${_gait_out_dir}/policy_sa.txt "0.5 0.1 0.04")
gait_policy_with_step_adjustment(${_gait_out_dir}/policy_sa_bad.txt "3 0.08 0.03")
gait_expect_usage_error(policy.bad_step_adjustment
  "--policy: .*policy_sa_bad.txt: line 2: step_adjustment gain = 3 is outside the accepted \\[0, 2\\]"
  --policy ${_gait_out_dir}/policy_sa_bad.txt --seconds 2)

# gait_summary_test(<name> <checks> <args>...): one run, its summary checked (check_summary.cmake).
function(gait_summary_test name checks)
  add_test(NAME gait.${name}
           COMMAND ${CMAKE_COMMAND} -DEXE=$<TARGET_FILE:cpgwalk-gait> -DSUMMARY=${_gait_out_dir}/${name}.json
                   "-DCHECKS=${checks}" -P ${_gait_tests_dir}/check_summary.cmake -- ${ARGN})
  set_tests_properties(gait.${name} PROPERTIES LABELS "gait" TIMEOUT 300)
endfunction()

# A policy plays with the step adjustment it was trained with (and the physics), unless a
# flag names one: then the three flags decide, the unnamed ones at their defaults, as
# `cpgwalk evaluate` does (take_policies_defaults).
gait_summary_test(policy_step_adjustment_from_the_policy
  "step_adjustment/gain=0.5..0.5|step_adjustment/max_m=0.1..0.1|step_adjustment/deadband_m=0.04..0.04|physics_preset=dt200_rows"
  --policy ${_gait_out_dir}/policy_sa.txt --seconds 2 --quiet)
gait_summary_test(policy_step_adjustment_flags_decide
  "step_adjustment/gain=1..1|step_adjustment/max_m=0.08..0.08|step_adjustment/deadband_m=0.03..0.03"
  --policy ${_gait_out_dir}/policy_sa.txt --step-adjustment-gain 1 --seconds 2 --quiet)
gait_summary_test(policy_step_adjustment_turned_off "!step_adjustment|fell=OFF"
  --policy ${_gait_out_dir}/policy_sa.txt --step-adjustment-gain 0 --seconds 2 --quiet)
# A baseline walk records the adjustment it walked with.
gait_summary_test(walk_step_adjustment_recorded
  "settings/step_adjustment/gain=0.5..0.5|settings/step_adjustment/deadband_m=0..0|fell=OFF"
  --vx 0.2 --seconds 2 --step-adjustment-gain 0.5 --step-adjustment-deadband-m 0 --quiet)

# gait_compare_test(<name> <A args> <B args> <same keys> <differing keys> [SAME_CSV]): two
# runs, their summaries compared (compare_runs.cmake; arguments and keys "|"-separated).
function(gait_compare_test name a_args b_args same differ)
  set(same_csv OFF)
  if("SAME_CSV" IN_LIST ARGN)
    set(same_csv ON)
  endif()
  add_test(NAME gait.${name}
           COMMAND ${CMAKE_COMMAND} -DEXE=$<TARGET_FILE:cpgwalk-gait> -DOUT_PREFIX=${_gait_out_dir}/${name}
                   "-DA_ARGS=${a_args}" "-DB_ARGS=${b_args}" "-DSAME=${same}" "-DDIFFER=${differ}"
                   -DSAME_CSV=${same_csv} -P ${_gait_tests_dir}/compare_runs.cmake)
  set_tests_properties(gait.${name} PROPERTIES LABELS "gait" TIMEOUT 600)
endfunction()

set(_gait_pushed "--policy|${_gait_shipped_policy}|--scenario|a|--push|300|--seconds|9|--quiet")
set(_gait_outcome "fell|sim_seconds|reward|distance_m|objectives_conquered")
# Off (gain 0, whatever its bound) is the engine without it; on, a pushed walk is another walk.
gait_compare_test(policy_step_adjustment_off_is_without_it
  "${_gait_pushed}" "${_gait_pushed}|--step-adjustment-gain|0|--step-adjustment-max-m|0.3" "${_gait_outcome}" "")
gait_compare_test(policy_step_adjustment_changes_a_pushed_walk
  "${_gait_pushed}" "${_gait_pushed}|--step-adjustment-gain|0.5" "" "${_gait_outcome}")

# The same for a baseline walk: off is the walk it was, row for row; on (even unpushed: the
# gait's own sway exceeds the deadband at times) lands the feet elsewhere. Measured over
# this 4 s walk: the final base 0.369 m forward off, 0.375 m on.
set(_gait_walk "--scenario|a|--vx|0.2|--seconds|4|--quiet")
gait_compare_test(walk_step_adjustment_off_is_without_it
  "${_gait_walk}" "${_gait_walk}|--step-adjustment-gain|0|--step-adjustment-deadband-m|0" "" "" SAME_CSV)
gait_compare_test(walk_step_adjustment_changes_the_walk
  "${_gait_walk}" "${_gait_walk}|--step-adjustment-gain|0.5" "steps_taken"
  "final_base_xyz_yaw/0|final_base_xyz_yaw/1|distance_m")
