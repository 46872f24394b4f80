// Placeholder: filled by the friction test family.
#include <gtest/gtest.h>
