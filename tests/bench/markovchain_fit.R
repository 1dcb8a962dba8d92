# R's markovchain::markovchainFit (MLE, with its default confidence intervals) on a "k,age" CSV.
# Usage: Rscript markovchain_fit.R AGES.csv OUT_MATRIX.csv
# Prints "read_seconds X" and "fit_seconds Y"; writes the estimate with rows/columns in state order.
args <- commandArgs(trailingOnly = TRUE)
suppressMessages(library(markovchain))
t0 <- proc.time()[["elapsed"]]
cols <- scan(args[1], what = list(integer(), integer()), sep = ",", skip = 1, quiet = TRUE)
ages <- as.character(cols[[2]])
t1 <- proc.time()[["elapsed"]]
fit <- markovchainFit(data = ages, method = "mle")
t2 <- proc.time()[["elapsed"]]
P <- fit$estimate@transitionMatrix
order <- as.character(sort(as.integer(rownames(P))))
P <- P[order, order]
write.table(P, args[2], sep = ",", row.names = FALSE, col.names = FALSE)
cat(sprintf("read_seconds %.3f\nfit_seconds %.3f\n", t1 - t0, t2 - t1))
