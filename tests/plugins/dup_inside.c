/* Test library with two nodes of the same id: the host must refuse it. */
#define TEST_NODE_ID "test.dup_inside.node"
#define TEST_SECOND_NODE_ID "test.dup_inside.node"
#include "minimal.h"
