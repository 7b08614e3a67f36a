/* Test library providing test.dup.node; libtest_dup_b provides the same id. */
#define TEST_NODE_ID "test.dup.node"
#include "minimal.h"
