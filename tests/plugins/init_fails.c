/* Test library whose init() reports failure: the host must refuse it. */
#define TEST_NODE_ID "test.init_fails.node"
#define TEST_INIT_RESULT false
#include "minimal.h"
