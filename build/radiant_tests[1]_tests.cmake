add_test([=[Sampling.WarpsRoundTrip]=]  /work/main/build/radiant_tests [==[--gtest_filter=Sampling.WarpsRoundTrip]==] --gtest_also_run_disabled_tests)
set_tests_properties([=[Sampling.WarpsRoundTrip]=]  PROPERTIES WORKING_DIRECTORY /work/main/build SKIP_REGULAR_EXPRESSION [==[\[  SKIPPED \]]==] LABELS unit)
set(  radiant_tests_TESTS Sampling.WarpsRoundTrip)
