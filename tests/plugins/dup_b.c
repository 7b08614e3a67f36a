/* Test library providing test.dup.node (also in libtest_dup_a) and test.dup.only_b. */
#define TEST_NODE_ID "test.dup.node"
#define TEST_SECOND_NODE_ID "test.dup.only_b"
#include "minimal.h"
