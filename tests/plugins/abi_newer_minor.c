/* Test library built for a newer minor of ABI 1 than the host's: the host refuses it. */
#define TEST_NODE_ID "test.abi_newer_minor.node"
#define TEST_ABI_MINOR (SACCADE_ABI_MINOR + 1)
#include "minimal.h"
