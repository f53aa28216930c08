// Test entry point shared by every suite: a fixed seed makes any randomised
// test reproducible run after run.
#include <gtest/gtest.h>

#include <cstdlib>

int main(int argc, char** argv) {
  ::testing::InitGoogleTest(&argc, argv);
  ::testing::GTEST_FLAG(random_seed) = 1;
  std::srand(1);
  return RUN_ALL_TESTS();
}
