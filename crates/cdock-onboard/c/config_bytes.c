/*
 * Prints the bytes of CDOCK_CONFIG (config.h, written by `cdock export onboard`) as hex on
 * one line, "CONFIG <hex>": the test of the initialiser compares them with the Rust
 * configuration it was written from.
 */
#include <stdio.h>

#include "config.h"

int main(void) {
    const unsigned char *bytes = (const unsigned char *)&CDOCK_CONFIG;
    size_t i;
    printf("CONFIG ");
    for (i = 0; i < sizeof CDOCK_CONFIG; ++i) {
        printf("%02x", bytes[i]);
    }
    printf("\n");
    return 0;
}
