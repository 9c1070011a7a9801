# GENERATED FILE -- do not edit. Regenerate with `derive all` (templates/c/Makefile.j2).
# Generator: derive 0.1.0 / codegen c-4
# Model data sha256: 61b2821a3999e6abcb9506d4d99c3c561fe2b8553d27afa49975aa5cd472b551
#
# Plain Makefile for the ADE arm C99 library: `make` builds libade_arm.a (double);
# `make SINGLE=1` builds the float variant (defines ADE_SINGLE_PRECISION; callers must define it too).
# Cross-compiling: `make CC=arm-none-eabi-gcc AR=arm-none-eabi-ar CFLAGS="-O2 -mcpu=cortex-m4 ..."`.
# The compiler, archiver and flags of the last build are kept in $(FLAGS_FILE): a build with other
# ones rebuilds everything, so a cross-compile after a host build never leaves a host object behind.
CC      ?= cc
AR      ?= ar
CFLAGS  ?= -O2
WARN     = -std=c99 -Wall -Wextra -Wpedantic -Wconversion -Wdouble-promotion -Wshadow
DEFS     = $(if $(SINGLE),-DADE_SINGLE_PRECISION,)
SOURCES  = ade_arm.c ade_sensors.c ade_dynamics.c ade_traj.c ade_ctrl.c
OBJECTS  = $(SOURCES:.c=.o)
FLAGS_FILE = .ade_build_flags
# What the objects depend on besides their sources, as one line (single quotes escaped for the shell).
BUILD_FLAGS = $(subst ','\'',$(CC) $(WARN) $(DEFS) $(CFLAGS) | $(AR))

.PHONY: all clean FORCE

all: libade_arm.a

# Rewritten only when the flags differ from the last build's, so that its date marks a change.
$(FLAGS_FILE): FORCE
	@if [ "$$(cat $@ 2>/dev/null)" != '$(BUILD_FLAGS)' ]; then printf '%s\n' '$(BUILD_FLAGS)' > $@; fi

%.o: %.c ade_arm.h $(FLAGS_FILE)
	$(CC) $(WARN) $(DEFS) $(CFLAGS) -c $< -o $@

libade_arm.a: $(OBJECTS) $(FLAGS_FILE)
	rm -f $@
	$(AR) rcs $@ $(OBJECTS)

clean:
	rm -f $(OBJECTS) libade_arm.a $(FLAGS_FILE)
