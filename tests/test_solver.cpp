// Placeholder: filled by the solver test family.
#include <gtest/gtest.h>
