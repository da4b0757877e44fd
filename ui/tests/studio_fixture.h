#pragma once
// The fixture of the studio's tests: a MainWindow on the Xvfb display with a scene open,
// and waits on conditions with a generous timeout (2-core machines under load).
#include <gtest/gtest.h>

#include <QCheckBox>
#include <QComboBox>
#include <QLineEdit>
#include <QTest>

#include "main_window.h"

using namespace tomato;
using namespace tomato::studio;

inline constexpr int kTimeoutMs = 60000;
inline const QString kScene = TOMATO_SOURCE_DIR "/scenes/handkerchief.tomato";

class StudioTest : public ::testing::Test {
  protected:
    // The scene each test starts from.
    virtual QString sceneFile() const { return kScene; }
    void SetUp() override {
        window_ = std::make_unique<MainWindow>();
        window_->resize(1000, 700);
        window_->show();
        ASSERT_TRUE(QTest::qWaitForWindowExposed(window_.get(), kTimeoutMs));
        ASSERT_TRUE(window_->openFile(sceneFile())) << window_->messageText().toStdString();
        waitIdle();
    }
    void TearDown() override {
        // No prompt about unsaved changes on the way out.
        window_->document()->undoStack()->setClean();
        window_.reset();
    }
    Simulation* sim() { return window_->simulation(); }
    void waitIdle() {
        ASSERT_TRUE(
            QTest::qWaitFor([&] { return sim()->hasWorld() && !sim()->isBusy(); }, kTimeoutMs))
            << window_->messageText().toStdString();
    }
    void stepFrames(int n) {
        for (int i = 0; i < n; ++i) {
            const long long before = sim()->framesDone();
            sim()->step();
            ASSERT_TRUE(QTest::qWaitFor([&] { return sim()->framesDone() > before; }, kTimeoutMs))
                << window_->messageText().toStdString();
        }
        waitIdle();
    }
    QLineEdit* edit(const std::string& label) {
        auto* e = qobject_cast<QLineEdit*>(window_->propertyEditor()->field(label));
        EXPECT_NE(e, nullptr) << label;
        return e;
    }
    void type(QLineEdit* e, const QString& text) {
        e->setFocus();
        e->setText(text);
        QTest::keyClick(e, Qt::Key_Return);
    }
    // Picks `text` in the choice field `label`, as a click in its list would.
    void choose(const std::string& label, const QString& text) {
        auto* box = qobject_cast<QComboBox*>(window_->propertyEditor()->field(label));
        ASSERT_NE(box, nullptr) << label;
        const int i = box->findText(text);
        ASSERT_GE(i, 0) << text.toStdString();
        box->setCurrentIndex(i);
        Q_EMIT box->activated(i);
    }
    // Clicks the flag field `label`.
    void click(const std::string& label) {
        auto* box = qobject_cast<QCheckBox*>(window_->propertyEditor()->field(label));
        ASSERT_NE(box, nullptr) << label;
        QTest::mouseClick(box, Qt::LeftButton, {}, QPoint(8, box->height() / 2));
    }
    std::unique_ptr<MainWindow> window_;
};
