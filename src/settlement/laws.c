/* crossdyn settlement laws: the table. A law is one row: its file
 * (law_<name>.c) defines the xd_settlement_law, and one line here lists it
 * (the index is its xd_settlement_law_id, params.h, and the word of
 * [settlement] law). docs/settlement.md, "Adding a law". */
#include <stddef.h>

#include "settlement/law_impl.h"

#define XD_LAWS(X)                                                            \
  X(paper, "paper")                                                           \
  X(sato, "sato")                                                             \
  X(shenton, "shenton")                                                       \
  X(li_selig, "li-selig")                                                     \
  X(varandas, "varandas")                                                     \
  X(paper_gradual, "paper-gradual")

#define XD_LAW_ROW(id, word) &xd_settlement_law_##id,
#define XD_LAW_WORD(id, word) word,

const xd_settlement_law *const xd_settlement_laws[] = {XD_LAWS(XD_LAW_ROW)
                                                           NULL};
const char *const xd_settlement_law_words[] = {XD_LAWS(XD_LAW_WORD) NULL};

const size_t xd_settlement_num_laws =
    sizeof xd_settlement_laws / sizeof xd_settlement_laws[0] - 1;

const xd_settlement_law *xd_settlement_law_of(const xd_settlement_params *sp) {
  if (!sp || sp->law < 0 || (size_t)sp->law >= xd_settlement_num_laws)
    return &xd_settlement_law_paper;
  return xd_settlement_laws[sp->law];
}
