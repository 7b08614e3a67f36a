/* Test library built for a future ABI major: the host must refuse it. */
#define TEST_NODE_ID "test.abi2.node"
#define TEST_ABI_MAJOR 2
#define TEST_ABI_MINOR 0
#include "minimal.h"
