include(GoogleTest)
# Tests are grouped by the part they test: tests/<part>/test_*.cpp (core, io, stats, solver,
# dem, calibration, map, cli, faults, golden). Every file is one GoogleTest executable; its tests
# are discovered by ctest under the name <part>.<Suite>.<Test> and carry two labels: the part
# (`ctest -L dem`) and the speed, `fast` or `slow`.
# The Python module's tests (tests/python/test_*.py, pytest) are added below only when the
# module is built (GRANLC_BUILD_PYTHON, docs/python.md), labelled `python` and `fast`.
# granlc_cli_driver gives tests the command-line front end (runGranlc) and the command
# registry, so a test can define and register its own Command; granlc_cli_histogram the
# histogram inputs of compare-experiment (cli/histogram/).
#
# Labels: every test is `fast` or `slow`. `ctest -L fast` is the edit–test loop (≤ 60 s on
# 2 cores); `slow` holds the tests that take seconds each (brute-force comparisons, energy
# conservation over long runs, the fault fuzz and the kill/resume campaign, browser and
# plot rendering). The README's test command runs both. GRANLC_SLOW_TESTS is the one list
# of slow tests (gtest filter patterns); a test not matched by it is fast.
set(GRANLC_SLOW_TESTS
    "AllKinds/PlotKindTest.*"
    "CapsulePairList.NoMissedPairsAndMarginIndependentTrajectory"
    "CompareExperimentTest.*"
    "ConstantStress.*"
    "DemCliTest.StopAndResumeEqualsTheUninterruptedRun"
    "DemEngine.ElasticGasConservesEnergyToSecondOrder"
    "DriveFit.NinetyFivePercentIntervalsCoverTheTruth"
    "DriveFit.ProfileOffsetRecoversCoefficientsAndOffset"
    "FaultFuzz.*"
    "FaultResume.*"
    "Faults.Case03CheckpointsTruncatedAtEveryObjectBoundaryAreRefused"
    "Faults.Case05ASweepStoppedBySigtermContinuesFromTheCheckpoint"
    "GranlcBinary.SolveProgressOnlyOnATerminalAndNotQuiet"
    "ImportCliTest.DemRunsImportToTheirOwnAnalysisAndCalibrateInAMixture"
    "JointDriveFit.*NinetyFivePercentIntervalsCoverTheTruth"
    "MapCliTest.InterruptedMapKeepsFinishedRowsAndResumesToTheSameMap"
    "OrientationalAutocorrelation.FreeRotationalDiffusionWithinTwoPercent"
    "RegimeMap.ContinuationAcrossABistableRegionFindsBothBranches"
    "OrientationalAutocorrelation.JackknifeErrorMatchesReplicateScatter"
    "PlotTest.DefaultSizeIsOnePaperColumnAndPdfWorks"
    "RealDemRunTest.*"
    "ReportTest.*"
    "Resume.InterruptedRunEqualsTheUninterruptedOne"
    "ShapeContact.RandomPairsAgainstBruteForceAndSymmetric"
    "ShapeEngine.*"
    "ShapeProtocol.*"
    "SolveModesTest.StrainRunRestartedFromFileEqualsOneRun"
    "SolverConvergence.*"
    "SolverDynamics.*"
    "SolverEquilibrium.*"
    "SolverJeffery.PureDriftMatchesExactTransportSpectrally"
    "Superellipsoid.BoundingRadiusAndCapsuleContainSampledSurface"
    "SweepTest.*")
list(JOIN GRANLC_SLOW_TESTS ":" GRANLC_SLOW_FILTER)

file(GLOB GRANLC_TEST_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*/test_*.cpp)
foreach(src ${GRANLC_TEST_SOURCES})
  get_filename_component(name ${src} NAME_WE)
  get_filename_component(dir ${src} DIRECTORY)
  get_filename_component(part ${dir} NAME)
  add_executable(${name} ${src})
  target_link_libraries(${name} PRIVATE granlc_cli_driver granlc_cli_histogram granlc_solver granlc_dem granlc_stats granlc_io granlc_core
                        tomlplusplus::tomlplusplus GTest::gtest_main GTest::gmock
                        granlc_warnings)
  if(TARGET granlc_calibration)
    target_link_libraries(${name} PRIVATE granlc_calibration)
  endif()
  if(TARGET granlc_map)
    target_link_libraries(${name} PRIVATE granlc_map)
  endif()
  target_compile_definitions(${name} PRIVATE GRANLC_BINARY="$<TARGET_FILE:granlc>"
                             GRANLC_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
  add_dependencies(${name} granlc)
  gtest_discover_tests(${name} DISCOVERY_TIMEOUT 60 TEST_PREFIX "${part}." TEST_FILTER "-${GRANLC_SLOW_FILTER}"
                       TEST_LIST ${name}_FAST PROPERTIES TIMEOUT 600 LABELS fast)
  # The fault fuzz (≈ 5 min) starts first, so that ctest -j2 runs the rest beside it.
  set(cost 0)
  if(name STREQUAL "test_fault_fuzz")
    set(cost 1000)
  endif()
  gtest_discover_tests(${name} DISCOVERY_TIMEOUT 60 TEST_PREFIX "${part}." TEST_FILTER "${GRANLC_SLOW_FILTER}"
                       TEST_LIST ${name}_SLOW PROPERTIES TIMEOUT 1500 LABELS slow COST ${cost})
  # The part's label next to the speed label: set after the discovered tests are read, from
  # the lists of their names (gtest_discover_tests itself cannot give a list-valued property).
  set(labels_file ${CMAKE_CURRENT_BINARY_DIR}/${name}_labels.cmake)
  file(WRITE ${labels_file}
       "if(${name}_FAST)\n  set_tests_properties(\${${name}_FAST} PROPERTIES LABELS \"fast;${part}\")\nendif()\n"
       "if(${name}_SLOW)\n  set_tests_properties(\${${name}_SLOW} PROPERTIES LABELS \"slow;${part}\")\nendif()\n")
  set_property(DIRECTORY APPEND PROPERTY TEST_INCLUDE_FILES ${labels_file})
endforeach()

# The Python module (python/, docs/python.md): one ctest test per pytest file, run against
# build/python with the granlc executable to compare with.
if(TARGET _granlc)
  file(GLOB GRANLC_PYTHON_TESTS CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/python/test_*.py)
  foreach(src ${GRANLC_PYTHON_TESTS})
    get_filename_component(name ${src} NAME_WE)
    string(REGEX REPLACE "^test_" "" name ${name})
    add_test(NAME python.${name} COMMAND ${Python3_EXECUTABLE} -m pytest -q -p no:cacheprovider ${src}
             WORKING_DIRECTORY ${CMAKE_CURRENT_BINARY_DIR})
    set_tests_properties(python.${name} PROPERTIES LABELS "fast;python" TIMEOUT 600
      ENVIRONMENT "PYTHONPATH=${PROJECT_BINARY_DIR}/python;GRANLC_BINARY=$<TARGET_FILE:granlc>;GRANLC_SOURCE_DIR=${PROJECT_SOURCE_DIR};MPLBACKEND=Agg")
  endforeach()
endif()
