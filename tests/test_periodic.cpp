// Placeholder: filled by the periodic test family.
#include <gtest/gtest.h>
