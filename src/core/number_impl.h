/* crossdyn (private): the one strict reading of a decimal number, for
 * every number a user types outside a unit (sweep axes, --cycle,
 * --tolerance, --window, --set of the commands, converge's --dx, status
 * files). */
#ifndef CROSSDYN_NUMBER_IMPL_H
#define CROSSDYN_NUMBER_IMPL_H

/* A decimal number at the start of s: [+-] digits [. digits] [(e|E) [+-]
 * digits], at least one mantissa digit; never hexadecimal, inf, nan or a
 * word strtod accepts. 0 with *v (finite) and *end just after it; -1 when s
 * does not start with one or its value overflows a double. */
int xd_number_prefix(const char *s, double *v, const char **end);

/* The whole of s, blanks around it allowed: 0 with *v, or -1. */
int xd_number_parse(const char *s, double *v);

#endif
