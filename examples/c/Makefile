# Build the plain-C example against generated/ alone: no Python, no CasADi.
CC ?= cc
CFLAGS ?= -std=c99 -O2 -Wall -pedantic
GENERATED := ../../generated

step_response: step_response.c $(wildcard $(GENERATED)/*.c $(GENERATED)/*.h)
	$(CC) $(CFLAGS) -I$(GENERATED) step_response.c $(GENERATED)/*.c -lm -o $@

clean:
	rm -f step_response

.PHONY: clean
