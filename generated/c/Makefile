# GENERATED FILE -- do not edit. Regenerate with `derive all` (templates/c/Makefile.j2).
# Generator: derive 0.1.0 / codegen c-2
# Model data sha256: 0c79811e5a4b12e0b03d423544722acb5afb3301eabcb04d5040612181c30314
#
# Plain Makefile for the ADE arm C99 library: `make` builds libade_arm.a (double);
# `make SINGLE=1` builds the float variant (defines ADE_SINGLE_PRECISION; callers must define it too).
# Cross-compiling: `make CC=arm-none-eabi-gcc AR=arm-none-eabi-ar CFLAGS="-O2 -mcpu=cortex-m4 ..."`.
CC      ?= cc
AR      ?= ar
CFLAGS  ?= -O2
WARN     = -std=c99 -Wall -Wextra -Wpedantic -Wconversion -Wdouble-promotion -Wshadow
DEFS     = $(if $(SINGLE),-DADE_SINGLE_PRECISION,)

.PHONY: all clean

all: libade_arm.a

ade_arm.o: ade_arm.c ade_arm.h
	$(CC) $(WARN) $(DEFS) $(CFLAGS) -c ade_arm.c -o $@

libade_arm.a: ade_arm.o
	$(AR) rcs $@ ade_arm.o

clean:
	rm -f ade_arm.o libade_arm.a
