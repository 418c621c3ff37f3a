/* AEROROM_API marks the symbols the aerorom libraries export. The libraries are compiled with
 * hidden visibility: everything else is internal. */
#ifndef AEROROM_API_H
#define AEROROM_API_H
#if defined(_WIN32)
#define AEROROM_API
#elif defined(__GNUC__) || defined(__clang__)
#define AEROROM_API __attribute__((visibility("default")))
#else
#define AEROROM_API
#endif
#endif /* AEROROM_API_H */
