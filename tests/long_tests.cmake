# Read by ctest after the discovered gtest cases (tests/CMakeLists.txt, TEST_INCLUDE_FILES): the
# cases named here get the label `long` beside their layer's, and the sanitizer job of .ci/run
# leaves them out. Long: 30 s or more under the sanitizers. A name that no longer exists is
# reported, so that a renamed test cannot lose its label unnoticed. Times with ctest -j2 on the
# 2-core CI machine: Release; the sanitizer build (Debug -O1, ASan and UBSan).

function(flexdyn_long_tests layer)
  foreach(test IN LISTS ARGN)
    list(FIND flexdyn_${layer}_tests_TESTS "${test}" found)
    if(found EQUAL -1)
      message(WARNING "tests/long_tests.cmake: flexdyn_${layer}_tests has no test ${test}")
    else()
      set_tests_properties("${test}" PROPERTIES LABELS "${layer};long")
    endif()
  endforeach()
endfunction()

flexdyn_long_tests(verification
  DynamicsCantilever.SectionRotaryInertiaLumpingIsTheMoreAccurate  # 7.2 s; 99 s
  DynamicsSpinUp.HubFollowsTheProfileAndStiffeningBoundsTheTip  # 5.0 s; 59 s
  DynamicsRightAngleCantilever.FirstPeaksMatchSimoVuQuoc  # 3.2 s; 47 s
  # skipped unless FLEXDYN_LONG_TESTS is set: twice the elements of the one above
  DynamicsRightAngleCantilever.FirstPeaksMatchSimoVuQuocFinerMesh
  # 7.4 s; under the sanitizers about 90 s by the ratio of the spin-up above (not measured)
  JointsSpinUp.DrivenRevoluteJointReproducesThePrescribedRotation
)

flexdyn_long_tests(solvers
  JointDynamicsSolver.DrivenArmWithTheImplicitIntegrator  # 1.7-3.5 s (machine loaded); ~30 s
)
# Sanitizer times estimated at 13 times the Release ones (the ratio of the cases above).
flexdyn_long_tests(examples
  Examples.FourBarFlexibleFollowsItsDriveTheLoopClosureAndCarriesItsWeight  # 4.2 s; about 55 s
  Examples.DeployableBoomSettlesOnTheSpringsRestAnglesAndKeepsItsMomentum  # 2.8 s; about 36 s
  Examples.RobotArmFollowsItsDrivesAndVibratesAboutItsTarget  # 4.5 s; about 60 s
  Examples.Bauchau2016FourBarFollowsTheParallelogramWhileItsBarsTakeUpTheMisalignment  # 4.7 s; ~60 s
  Examples.Bauchau2016LateralBucklingStartsPastTheCriticalLoad  # 4.6 s; about 60 s
)
